from memsyn_cli.entry import main

main()
