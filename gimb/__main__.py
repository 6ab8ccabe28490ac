from gimb.cli import main

main()
