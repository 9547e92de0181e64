# Step answers found by poise-ga steps in the simulated robot (docs/ga.md), in the
# policy's step table format (docs/policy.md, "Step answers"). config tools/ga/steps.yaml, CMA-ES, 800 evaluations per answer, seed 1.
#   front rise [0, 0.026) s: objective 0.1452 over R1:11Nm@0.4,from=front R1:12.5Nm@0.4,from=front R1:14Nm@0.4,from=front (0 fall, 3 end in the stance)
#   behind rise [0, 0.0195) s: objective 0.1707 over R1:15Nm@0.4,from=back R1:18.5Nm@0.4,from=back R1:22Nm@0.4,from=back (0 fall, 3 end in the stance)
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
