"""The face model: mesh and regions, muscle rig, solver and face state."""
