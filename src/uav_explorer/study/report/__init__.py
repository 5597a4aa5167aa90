"""The sweep report: a sweep directory's trials (``trials``), their statistics (``stats``), the claims put
to a test (``claims``), the tables (``tables``) and table.md (``markdown``), the coverage figures
(``curves``), and the command that writes them all (``cli``: ``python -m uav_explorer.study.report DIR``).
"""
from uav_explorer.study.report.cli import main, write_report  # noqa: F401 (the sweep's and the command's)
