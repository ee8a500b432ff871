"""What a run's results become for a reader.

- :mod:`.tables`: metric tables (text and Markdown), minimum-result lines, study verdicts;
- :mod:`.plots`: the paper's figures (Figs. 10–12) from the trajectories;
- :mod:`.design_figures`: the controller-design figures of docs/controller-design.md
  (``platform-cosim design-figures``).
"""
