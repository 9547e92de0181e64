# Step answers found by poise-ga steps in the simulated robot (docs/ga.md), in the
# policy's step table format (docs/policy.md, "Step answers"). Each answer's band, what
# found it and its objective over its pushes:
#   front rise [0, 0.026) s: objective 0.1452 over R1:11Nm@0.4,from=front R1:12.5Nm@0.4,from=front R1:14Nm@0.4,from=front (0 fall, 3 end in the stance)
#   behind rise [0, 0.0195) s: objective 0.1707 over R1:15Nm@0.4,from=back R1:18.5Nm@0.4,from=back R1:22Nm@0.4,from=back (0 fall, 3 end in the stance)
#   side_shoulder from_left rise [0.0235, 0.028) s (in the optimiser [0, 0.026)): config tools/ga/steps_side.yaml, CMA-ES, 800 evaluations, seed 1, objective 0.9846 over R9:16Nm@0.4,from=left R9:18Nm@0.4,from=left R9:20Nm@0.4,from=left (1 fall, 2 end in the stance)
#   side_shoulder from_left rise [0, 0.0235) s (in the optimiser [0, 0.0225)): config tools/ga/steps_side.yaml, CMA-ES, 800 evaluations, seed 1, objective 1.911 over R9:20Nm@0.4,from=left R9:24Nm@0.4,from=left R9:28Nm@0.4,from=left (2 fall, 1 end in the stance)
#   side_knee from_left rise [0, 0.0145) s (in the optimiser [0, 0.026)): config tools/ga/steps_side.yaml, CMA-ES, 800 evaluations, seed 1, objective 1.246 over R10:16Nm@0.4,from=left R10:20Nm@0.4,from=left R10:24Nm@0.4,from=left (1 fall, 0 end in the stance)
trigger_radps: 0.35
early_radps: 0.05
trigger_window_s: 0.05
answers:
  - group: chest
    direction: front
    rise_s: [0, 0.026]
    keys:
      - {t_s: 0.0814759, q: {l_hip_roll: 0.156894, l_hip_pitch: -0.309505, l_knee: -0.133123, l_ankle_pitch: -0.344222, l_ankle_roll: 0.168278, r_hip_roll: 0.347645, r_hip_pitch: 0.135104, r_knee: -0.158546, r_ankle_pitch: -0.555223, r_ankle_roll: -0.0276235}}
      - {t_s: 0.176628, q: {l_hip_roll: 0.156894, l_hip_pitch: -0.309505, l_knee: -0.133123, l_ankle_pitch: -0.344222, l_ankle_roll: 0.168278, r_hip_roll: 0.347645, r_hip_pitch: 0.135104, r_knee: -0.158546, r_ankle_pitch: -0.555223, r_ankle_roll: -0.0276235}}
      - {t_s: 0.276628, q: {l_hip_roll: -0.0758706, l_hip_pitch: -0.106996, l_knee: -0.0614251, l_ankle_pitch: 0.345105, l_ankle_roll: -0.0180553, r_hip_roll: -0.19108, r_hip_pitch: 0.0420059, r_knee: -0.187709, r_ankle_pitch: -0.347, r_ankle_roll: -0.105296}}
      - {t_s: 0.899824, q: {}}
  - group: chest
    direction: behind
    rise_s: [0, 0.0195]
    keys:
      - {t_s: 0.131383, q: {l_hip_roll: -0.286819, l_hip_pitch: -0.032496, l_knee: 0.653866, l_ankle_pitch: -0.253281, l_ankle_roll: 0.0975727, r_hip_roll: -0.180929, r_hip_pitch: 0.436405, r_knee: 0.780572, r_ankle_pitch: 0.228326, r_ankle_roll: 0.00401341}}
      - {t_s: 0.220048, q: {l_hip_roll: -0.286819, l_hip_pitch: -0.032496, l_knee: 0.653866, l_ankle_pitch: -0.253281, l_ankle_roll: 0.0975727, r_hip_roll: -0.180929, r_hip_pitch: 0.436405, r_knee: 0.780572, r_ankle_pitch: 0.228326, r_ankle_roll: 0.00401341}}
      - {t_s: 0.325217, q: {l_hip_roll: -0.0186224, l_hip_pitch: -0.59004, l_knee: 0.558291, l_ankle_pitch: 0.137837, l_ankle_roll: -0.101619, r_hip_roll: -0.130949, r_hip_pitch: -0.63613, r_knee: 0.52275, r_ankle_pitch: -0.437438, r_ankle_roll: 0.113187}}
      - {t_s: 0.804324, q: {}}
  - group: side_shoulder
    direction: from_left
    rise_s: [0.0235, 0.028]
    keys:
      - {t_s: 0.0588368, q: {l_hip_roll: 0.253237, l_hip_pitch: 0.596371, l_knee: 0.860132, l_ankle_pitch: -0.213091, l_ankle_roll: -0.272114, r_hip_roll: -0.299303, r_hip_pitch: -0.58658, r_knee: -0.213745, r_ankle_pitch: -0.431099, r_ankle_roll: 0.173345}}
      - {t_s: 0.2491, q: {l_hip_roll: 0.253237, l_hip_pitch: 0.596371, l_knee: 0.860132, l_ankle_pitch: -0.213091, l_ankle_roll: -0.272114, r_hip_roll: -0.299303, r_hip_pitch: -0.58658, r_knee: -0.213745, r_ankle_pitch: -0.431099, r_ankle_roll: 0.173345}}
      - {t_s: 0.389025, q: {l_hip_roll: 0.118387, l_hip_pitch: 0.0633363, l_knee: 0.0774459, l_ankle_pitch: -0.57905, l_ankle_roll: 0.255848, r_hip_roll: 0.109918, r_hip_pitch: 0.318587, r_knee: -0.301433, r_ankle_pitch: 0.0765644, r_ankle_roll: -0.0328503}}
      - {t_s: 0.686879, q: {}}
  - group: side_shoulder
    direction: from_left
    rise_s: [0, 0.0235]
    keys:
      - {t_s: 0.0734182, q: {l_hip_roll: -0.35, l_hip_pitch: 0.232965, l_knee: 0.205274, l_ankle_pitch: -0.0780723, l_ankle_roll: -0.35, r_hip_roll: 0.307587, r_hip_pitch: 0.456403, r_knee: -0.342957, r_ankle_pitch: 0.0540627, r_ankle_roll: 0.324804}}
      - {t_s: 0.18514, q: {l_hip_roll: -0.35, l_hip_pitch: 0.232965, l_knee: 0.205274, l_ankle_pitch: -0.0780723, l_ankle_roll: -0.35, r_hip_roll: 0.307587, r_hip_pitch: 0.456403, r_knee: -0.342957, r_ankle_pitch: 0.0540627, r_ankle_roll: 0.324804}}
      - {t_s: 0.303524, q: {l_hip_roll: 0.252535, l_hip_pitch: 0.159142, l_knee: -0.402567, l_ankle_pitch: 0.239196, l_ankle_roll: 0.256792, r_hip_roll: 0.35, r_hip_pitch: -0.167295, r_knee: -0.0708248, r_ankle_pitch: 0.218294, r_ankle_roll: -0.192732}}
      - {t_s: 1.06853, q: {}}
  - group: side_knee
    direction: from_left
    rise_s: [0, 0.0145]
    keys:
      - {t_s: 0.137926, q: {l_hip_roll: 0.122943, l_hip_pitch: 0.562614, l_knee: -0.322784, l_ankle_pitch: -0.217921, l_ankle_roll: -0.119176, r_hip_roll: -0.126689, r_hip_pitch: -0.235788, r_knee: -0.163187, r_ankle_pitch: 0.293019, r_ankle_roll: 0.0237406}}
      - {t_s: 0.600947, q: {l_hip_roll: 0.122943, l_hip_pitch: 0.562614, l_knee: -0.322784, l_ankle_pitch: -0.217921, l_ankle_roll: -0.119176, r_hip_roll: -0.126689, r_hip_pitch: -0.235788, r_knee: -0.163187, r_ankle_pitch: 0.293019, r_ankle_roll: 0.0237406}}
      - {t_s: 1.15596, q: {l_hip_roll: 0.0148528, l_hip_pitch: 0.204198, l_knee: -0.224102, l_ankle_pitch: 0.0122168, l_ankle_roll: 0.0910048, r_hip_roll: 0.101148, r_hip_pitch: -0.338457, r_knee: 0.243705, r_ankle_pitch: 0.0361586, r_ankle_roll: -0.0800563}}
      - {t_s: 1.95437, q: {}}
