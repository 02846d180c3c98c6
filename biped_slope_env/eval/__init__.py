"""The evaluation layer: the one episode runner, what an episode measures, statistics, checks, reports.

- :mod:`~biped_slope_env.eval.runner`: policies from their specs, episodes side by side, tasks sharded;
- :mod:`~biped_slope_env.eval.metrics`: the episode record's definitions and the meter;
- :mod:`~biped_slope_env.eval.stats`: intervals, summaries, paired tests, aggregates across seeds;
- :mod:`~biped_slope_env.eval.checks`: validation of the jobs' common arguments;
- :mod:`~biped_slope_env.eval.report`: command line, versions, JSON-safe values, markdown;
- :mod:`~biped_slope_env.eval.distributed`: the same map serially, in processes or on Ray.
"""
