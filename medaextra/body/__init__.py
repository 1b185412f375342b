"""The insect and the robot: morphology tables, the robot's geometry and mass models, analytic
kinematics, the generated URDF, the joint trajectories the networks learn, and how the reconstructed thesis
trajectories compare with the original recording."""
