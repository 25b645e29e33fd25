//! Fitting object models to measured data (images, masks, point clouds).
