from ssa_sim.cli import main

raise SystemExit(main())
