"""The thesis' experiments in simulation (tools/experiments/experiment.py): one module each, with describe(size) and
run(runner, size, tiny) that plans its trials, runs them through the runner and writes table.md, results.json and
the figures."""

# The thesis' goals (section 4.1).
GOALS = ("5,0", "4,2")
# Seeds no tuning saw (the controller was tuned on trials 1..35 of seed 1, the PnP threshold on seed 2, the CNNs'
# accuracy reported on seed 3).
REPORT_SEED = 10000


def alternating_goal_trials(n, first_seed=REPORT_SEED):
    """n trials on seeds first_seed.., the goal alternating (5,0), (4,2), ...: the thesis' 35 recorded vision
    trials covered both goals, so the perception experiments do too."""
    return [(first_seed + i, GOALS[i % 2]) for i in range(n)]
