//! The loop for one particle: step, find the first contact in the step, go to it exactly,
//! apply the impact model, restart the integrator from the rebound state; end with a fate.
