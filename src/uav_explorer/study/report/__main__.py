from uav_explorer.study.report.cli import main

main()
