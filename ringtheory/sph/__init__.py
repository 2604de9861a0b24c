"""A compact vectorised 2D SPH integrator (issue 5): placeholder until it lands."""
