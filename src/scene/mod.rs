//! The scene file: TOML schema (serde), validation into typed values with units, and errors
//! that name the file, the key, its line and column, and what is allowed.
