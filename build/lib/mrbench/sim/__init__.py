"""The simulated world: corridor geometry, pybullet bodies, camera."""
