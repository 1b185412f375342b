"""What the book runs, as functions of parameter objects and a seed: walks, the MI sweep, the thesis
controllers on the floor over seeds (adaptation), the self-organization study and its typed results,
checks of the robot, benchmarks, shipped artefacts."""
