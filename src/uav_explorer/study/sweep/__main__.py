from uav_explorer.study.sweep.run import main

main()
