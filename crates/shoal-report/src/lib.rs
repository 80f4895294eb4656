//! shoal-report: turns recorded runs into SVG figures and text tables. It depends on shoal-sim
//! (recording and metrics types) and shoal-geom only, and does no file I/O.
