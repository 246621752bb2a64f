//! `pointwise`: placeholder, filled in by its issue.
