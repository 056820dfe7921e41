"""Reliability under a live show: the soak run with its devices, faults, accounting and report.

``scripts/soak.py`` is the command; ``run.run_soak`` the run; ``rig`` the show with three fast
simulated devices; ``faults`` what is done to it; ``ledger`` the accounting of every input unit;
``disk`` the take's fillable disk; ``watch`` the frame and message logs; ``report`` the targets.
"""
