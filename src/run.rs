//! A whole run: particles in parallel (rayon), results merged in particle order.
