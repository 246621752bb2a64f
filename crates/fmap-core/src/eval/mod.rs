//! Evaluation of pointwise maps: geodesic errors, accuracy curves, coverage, bijectivity.
