# The two lunges of tools/ga/r1_lunge.yaml (poise-ga poses, CMA-ES: from the front 15 N·m with
# --seed 3 --evals 1000, from behind 22 N·m with --seed 1 --evals 300) as a step table whose
# answers hold the lunge to the end of a steps_sizes.yaml run (3.5 s after the push): what the
# lunge alone survives across push sizes (docs/policy.md, "Step answers"). A measurement, not a
# controller's table.
trigger_radps: 0.35
early_radps: 0.05
trigger_window_s: 0.05
answers:
  - group: chest
    direction: front
    rise_s: [0, 1]
    keys:
      - {t_s: 0.05, q: {l_ankle_pitch: -0.119652, l_ankle_roll: 0.111068, l_hip_pitch: -0.395524, l_hip_roll: -0.007938, l_knee: 0.125538, r_ankle_pitch: -0.535662, r_ankle_roll: -0.132692, r_hip_pitch: -0.713051, r_hip_roll: 0.130093, r_knee: -0.354081}}
      - {t_s: 3.6, q: {l_ankle_pitch: -0.119652, l_ankle_roll: 0.111068, l_hip_pitch: -0.395524, l_hip_roll: -0.007938, l_knee: 0.125538, r_ankle_pitch: -0.535662, r_ankle_roll: -0.132692, r_hip_pitch: -0.713051, r_hip_roll: 0.130093, r_knee: -0.354081}}
      - {t_s: 3.7, q: {l_ankle_pitch: -0.119652, l_ankle_roll: 0.111068, l_hip_pitch: -0.395524, l_hip_roll: -0.007938, l_knee: 0.125538, r_ankle_pitch: -0.535662, r_ankle_roll: -0.132692, r_hip_pitch: -0.713051, r_hip_roll: 0.130093, r_knee: -0.354081}}
      - {t_s: 3.9, q: {}}
  - group: chest
    direction: behind
    rise_s: [0, 1]
    keys:
      - {t_s: 0.05, q: {l_ankle_pitch: -0.388216, l_ankle_roll: 0.117242, l_hip_pitch: -0.568703, l_hip_roll: -0.034961, l_knee: 0.959869, r_ankle_pitch: 0.140962, r_ankle_roll: -0.154895, r_hip_pitch: 0.447734, r_hip_roll: 0.017233, r_knee: 1.0}}
      - {t_s: 3.6, q: {l_ankle_pitch: -0.388216, l_ankle_roll: 0.117242, l_hip_pitch: -0.568703, l_hip_roll: -0.034961, l_knee: 0.959869, r_ankle_pitch: 0.140962, r_ankle_roll: -0.154895, r_hip_pitch: 0.447734, r_hip_roll: 0.017233, r_knee: 1.0}}
      - {t_s: 3.7, q: {l_ankle_pitch: -0.388216, l_ankle_roll: 0.117242, l_hip_pitch: -0.568703, l_hip_roll: -0.034961, l_knee: 0.959869, r_ankle_pitch: 0.140962, r_ankle_roll: -0.154895, r_hip_pitch: 0.447734, r_hip_roll: 0.017233, r_knee: 1.0}}
      - {t_s: 3.9, q: {}}
