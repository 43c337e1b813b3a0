"""mtrrt: fast kinodynamic motion planning (RRT, B2U-RRT, MT-RRT) with a Rust core."""
