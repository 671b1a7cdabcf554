"""Training and evaluation on CPU (stable-baselines3, sb3-contrib, torch).

Commands (each ``--help`` lists its arguments, taken from the field docs of its ``Args``):

* ``python -m train.ppo --scenario NAME --timesteps N --out DIR [--seed S] [--n-envs E]
  [--resume] [--init-from heuristic] [--heuristic-hint]``: MaskablePPO with one policy shared by
  all our robots (:mod:`train.vec_env`), optional behaviour-cloning warm start (:mod:`train.bc`);
  ``--vec subproc`` steps the env copies in worker processes.
* ``python -m train.rllib --scenario NAME --iterations N --out DIR [--num-env-runners K]
  [--address ADDR] [--resume]``: Ray RLlib PPO (the ``rllib`` extra) on a local Ray or a cluster,
  same ``policy.pt`` format (:mod:`train.rllib_parts` holds the env adapter and masked module).
* ``python -m train.evaluate --agent {heuristic,random,PATH} ... --scenario NAME --episodes N
  --seed S --out FILE.json``: metrics with 95 % intervals, paired comparisons on identical seeds
  (:mod:`train.stats`).
* ``python -m train.report --results FILE.json --runs DIR --out DIR``: markdown and PNG plots.
* ``python -m train.demo``: train briefly, evaluate learned / heuristic / random, write a report.
"""
