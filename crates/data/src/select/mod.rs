//! Atom selection language (VMD / MDAnalysis style).
