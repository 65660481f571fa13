//! Counter-based random numbers: every value is a pure function of
//! (seed, stream, sample index, dimension), so renders are bitwise reproducible whatever the
//! thread count, tile order or process split.
