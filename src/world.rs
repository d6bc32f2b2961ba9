//! Everything a tracked particle needs, built once from a validated scene.
