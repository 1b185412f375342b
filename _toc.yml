# Table of contents: one executable chapter per figure group.
format: jb-book
root: book/intro
parts:
  - caption: Chapters
    chapters:
      - file: notebooks/00_morphology
      - file: notebooks/01_kiel_traces
      - file: notebooks/02_foot_loops_3d
      - file: notebooks/03_robot_and_joint_trajectories
      - file: notebooks/04_cpg
      - file: notebooks/05_premotor_network
      - file: notebooks/06_mi_sweep
      - file: notebooks/07_online_adaptation
      - file: notebooks/08_gait
      - file: notebooks/09_self_organized_gait
      - file: notebooks/10_emergence
      - file: notebooks/12_coordination
      - file: notebooks/11_explore
  - caption: Back matter
    chapters:
      - file: book/original
      - file: book/package
      - file: book/references
      - file: book/appendix
