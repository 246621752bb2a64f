//! Spectral shape descriptors on an `LbBasis`: HKS, WKS, landmark kernels.
