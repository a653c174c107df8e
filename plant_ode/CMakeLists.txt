# plant_ode/: the ODE multibody plant (tiltwin-plant). See plant_ode/README or docs/plant.md.
