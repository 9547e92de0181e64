# Step answers found by poise-ga steps in the simulated robot (docs/ga.md), in the
# policy's step table format (docs/policy.md, "Step answers"), by CMA-ES; per answer:
#   side_shoulder from_left rise [0.0235, 0.028) s (in the optimiser [0, 0.026)): config tools/ga/steps_side.yaml, CMA-ES, 800 evaluations, seed 1, objective 0.9846 over R9:16Nm@0.4,from=left R9:18Nm@0.4,from=left R9:20Nm@0.4,from=left (1 fall, 2 end in the stance)
#   side_shoulder from_left rise [0, 0.0235) s (in the optimiser [0, 0.0225)): config tools/ga/steps_side.yaml, CMA-ES, 800 evaluations, seed 1, objective 1.911 over R9:20Nm@0.4,from=left R9:24Nm@0.4,from=left R9:28Nm@0.4,from=left (2 fall, 1 end in the stance)
#   front rise [0.0215, 0.0275) s (in the optimiser [0.0215, 0.0275)): objective 0.3171 over R1:10Nm@1.5,from=front R1:12Nm@1.5,from=front R1:14Nm@1.5,from=front (0 fall, 3 end in the stance; tools/ga/steps.yaml, 600 evaluations, seed 1, closed loop)
#   front rise [0, 0.0215) s (in the optimiser [0, 0.0215)): objective 0.7798 over R1:16Nm@1.5,from=front R1:18Nm@1.5,from=front R1:20Nm@1.5,from=front R1:21Nm@1.5,from=front (1 fall, 2 end in the stance; tools/ga/steps_end_state.yaml, 600 evaluations, seed 1, closed loop)
#   behind rise [0.0155, 0.0185) s (in the optimiser [0.0155, 0.0175)): objective 0.09732 over R1:14Nm@1.5,from=back R1:15Nm@1.5,from=back R1:16Nm@1.5,from=back R1:17Nm@1.5,from=back (0 fall, 4 end in the stance; tools/ga/steps_end_state.yaml, 600 evaluations, seed 1, closed loop)
#   behind rise [0, 0.0155) s (in the optimiser [0, 0.0155)): objective 0.3686 over R1:18Nm@1.5,from=back R1:20Nm@1.5,from=back R1:22Nm@1.5,from=back R1:23Nm@1.5,from=back (0 fall, 2 end in the stance; tools/ga/steps_end_state.yaml, 600 evaluations, seed 1, closed loop)
#   side_knee from_left rise [0.0145, 0.0195) s (in the optimiser [0.0145, 0.0195)): objective 0.7134 over R10:17Nm@1.5,from=left R10:17Nm@1.5,from=right R10:19Nm@1.5,from=left R10:19Nm@1.5,from=right R10:21Nm@1.5,from=left (0 fall, 0 end in the stance; tools/ga/steps_side.yaml, 600 evaluations, seed 1, closed loop)
#   side_knee from_left rise [0, 0.0145) s (in the optimiser [0, 0.0145)): objective 1.072 over R10:22Nm@1.5,from=left R10:22Nm@1.5,from=right R10:24Nm@1.5,from=left R10:24Nm@1.5,from=right R10:26Nm@1.5,from=left (1 fall, 0 end in the stance; tools/ga/steps_side.yaml, 600 evaluations, seed 1, closed loop)
trigger_radps: 0.35
early_radps: 0.05
trigger_window_s: 0.05
answers:
  - group: chest
    direction: front
    rise_s: [0.0215, 0.0275]
    keys:
      - {t_s: 0.117896, q: {l_hip_roll: 0.163074, l_hip_pitch: -0.441137, l_knee: -0.425324, l_ankle_pitch: -0.421776, l_ankle_roll: 0.0599857, r_hip_roll: 0.309703, r_hip_pitch: 0.350902, r_knee: 0.275267, r_ankle_pitch: -0.337337, r_ankle_roll: -0.327917}}
      - {t_s: 0.167896, q: {l_hip_roll: 0.163074, l_hip_pitch: -0.441137, l_knee: -0.425324, l_ankle_pitch: -0.421776, l_ankle_roll: 0.0599857, r_hip_roll: 0.309703, r_hip_pitch: 0.350902, r_knee: 0.275267, r_ankle_pitch: -0.337337, r_ankle_roll: -0.327917}}
      - {t_s: 0.477084, q: {l_hip_roll: -0.154119, l_hip_pitch: -0.0888272, l_knee: -0.249259, l_ankle_pitch: 0.65, l_ankle_roll: 0.128782, r_hip_roll: -0.318384, r_hip_pitch: 0.29478, r_knee: -0.115547, r_ankle_pitch: -0.116535, r_ankle_roll: 0.0216046}}
      - {t_s: 0.833181, q: {}}
  - group: chest
    direction: front
    rise_s: [0, 0.0215]
    keys:
      - {t_s: 0.0548306, q: {l_hip_roll: -5.22526e-05, l_hip_pitch: -0.51314, l_knee: -0.261569, l_ankle_pitch: -0.58859, l_ankle_roll: 0.146518, r_hip_roll: 0.249289, r_hip_pitch: -0.176119, r_knee: -0.00170308, r_ankle_pitch: -0.309249, r_ankle_roll: -0.253528}}
      - {t_s: 0.179497, q: {l_hip_roll: -5.22526e-05, l_hip_pitch: -0.51314, l_knee: -0.261569, l_ankle_pitch: -0.58859, l_ankle_roll: 0.146518, r_hip_roll: 0.249289, r_hip_pitch: -0.176119, r_knee: -0.00170308, r_ankle_pitch: -0.309249, r_ankle_roll: -0.253528}}
      - {t_s: 0.657034, q: {l_hip_roll: -0.253517, l_hip_pitch: -0.30288, l_knee: -0.203663, l_ankle_pitch: -0.65, l_ankle_roll: 0.0491003, r_hip_roll: -0.182321, r_hip_pitch: 0.38614, r_knee: -0.218288, r_ankle_pitch: -0.132488, r_ankle_roll: -0.00448917}}
      - {t_s: 0.963831, q: {}}
  - group: chest
    direction: behind
    rise_s: [0.0155, 0.0185]
    keys:
      - {t_s: 0.0938017, q: {l_hip_roll: -0.287223, l_hip_pitch: -0.75, l_knee: 0.0655973, l_ankle_pitch: 0.151784, l_ankle_roll: 0.158605, r_hip_roll: -0.274247, r_hip_pitch: 0.0166435, r_knee: 0.208667, r_ankle_pitch: 0.0824822, r_ankle_roll: -0.29415}}
      - {t_s: 0.171969, q: {l_hip_roll: -0.287223, l_hip_pitch: -0.75, l_knee: 0.0655973, l_ankle_pitch: 0.151784, l_ankle_roll: 0.158605, r_hip_roll: -0.274247, r_hip_pitch: 0.0166435, r_knee: 0.208667, r_ankle_pitch: 0.0824822, r_ankle_roll: -0.29415}}
      - {t_s: 0.271969, q: {l_hip_roll: 0.232711, l_hip_pitch: -0.0132471, l_knee: -0.380342, l_ankle_pitch: 0.505869, l_ankle_roll: 0.0718567, r_hip_roll: 0.0759334, r_hip_pitch: 0.351058, r_knee: -0.458339, r_ankle_pitch: -0.0886841, r_ankle_roll: -0.0384544}}
      - {t_s: 0.645206, q: {}}
  - group: chest
    direction: behind
    rise_s: [0, 0.0155]
    keys:
      - {t_s: 0.131838, q: {l_hip_roll: -0.262267, l_hip_pitch: -0.0808984, l_knee: 0.311061, l_ankle_pitch: 0.138359, l_ankle_roll: -0.0104809, r_hip_roll: -0.248593, r_hip_pitch: 0.65, r_knee: 0.299472, r_ankle_pitch: 0.331981, r_ankle_roll: 0.0906668}}
      - {t_s: 0.181838, q: {l_hip_roll: -0.262267, l_hip_pitch: -0.0808984, l_knee: 0.311061, l_ankle_pitch: 0.138359, l_ankle_roll: -0.0104809, r_hip_roll: -0.248593, r_hip_pitch: 0.65, r_knee: 0.299472, r_ankle_pitch: 0.331981, r_ankle_roll: 0.0906668}}
      - {t_s: 0.47292, q: {l_hip_roll: 0.283967, l_hip_pitch: -0.0741932, l_knee: 0.183927, l_ankle_pitch: -0.104294, l_ankle_roll: -0.0509482, r_hip_roll: -0.079666, r_hip_pitch: -0.141207, r_knee: 0.529998, r_ankle_pitch: -0.223528, r_ankle_roll: 0.257879}}
      - {t_s: 0.825771, q: {}}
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
    rise_s: [0.0145, 0.0195]
    keys:
      - {t_s: 0.0678572, q: {l_hip_roll: 0.219903, l_hip_pitch: 0.619604, l_knee: -0.0947421, l_ankle_pitch: -0.149155, l_ankle_roll: 0.120664, r_hip_roll: -0.216134, r_hip_pitch: 0.19661, r_knee: 0.345135, r_ankle_pitch: -0.3781, r_ankle_roll: 0.143445}}
      - {t_s: 0.284613, q: {l_hip_roll: 0.219903, l_hip_pitch: 0.619604, l_knee: -0.0947421, l_ankle_pitch: -0.149155, l_ankle_roll: 0.120664, r_hip_roll: -0.216134, r_hip_pitch: 0.19661, r_knee: 0.345135, r_ankle_pitch: -0.3781, r_ankle_roll: 0.143445}}
      - {t_s: 0.896654, q: {l_hip_roll: 0.239464, l_hip_pitch: -0.028456, l_knee: -0.0031534, l_ankle_pitch: -0.263167, l_ankle_roll: 0.0906443, r_hip_roll: 0.122286, r_hip_pitch: -0.141954, r_knee: 0.146324, r_ankle_pitch: 0.00392941, r_ankle_roll: -0.0787301}}
      - {t_s: 1.43358, q: {}}
  - group: side_knee
    direction: from_left
    rise_s: [0, 0.0145]
    keys:
      - {t_s: 0.137926, q: {l_hip_roll: 0.122943, l_hip_pitch: 0.562614, l_knee: -0.322784, l_ankle_pitch: -0.217921, l_ankle_roll: -0.119176, r_hip_roll: -0.126689, r_hip_pitch: -0.235788, r_knee: -0.163187, r_ankle_pitch: 0.293019, r_ankle_roll: 0.0237406}}
      - {t_s: 0.600947, q: {l_hip_roll: 0.122943, l_hip_pitch: 0.562614, l_knee: -0.322784, l_ankle_pitch: -0.217921, l_ankle_roll: -0.119176, r_hip_roll: -0.126689, r_hip_pitch: -0.235788, r_knee: -0.163187, r_ankle_pitch: 0.293019, r_ankle_roll: 0.0237406}}
      - {t_s: 1.15596, q: {l_hip_roll: 0.0148528, l_hip_pitch: 0.204198, l_knee: -0.224102, l_ankle_pitch: 0.0122168, l_ankle_roll: 0.0910048, r_hip_roll: 0.101148, r_hip_pitch: -0.338457, r_knee: 0.243705, r_ankle_pitch: 0.0361586, r_ankle_roll: -0.0800563}}
      - {t_s: 1.95437, q: {}}
