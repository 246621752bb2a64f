//! `coupled-solve`: placeholder, filled in by its issue.
