"""ILGM against other learners at equal trial budgets (``ilgm baselines EXPERIMENT``).

On an experiment's Gymnasium environment (``ilgm.gym``): uniform random plans, CMA-ES per
input condition (``cma``), PPO and SAC (Stable-Baselines3, CPU) and ILGM itself in both
profiles, each for the paper's MAXBABBLE trials and several seeds, tested after every tenth
of the budget. Measured: test success over training with 95% bands, the final test success,
and the grasp repertoire (``ilgm.baselines.repertoire``). Modules: ``runner`` (the tasks),
``table`` (rows, intervals, curves), ``plot`` (the figure), ``cli`` (the command), one module
per learner. Nothing here is imported by the package's start-up.
"""
