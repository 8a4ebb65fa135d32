//! Explicit shell finite elements: Belytschko-Tsay shells, materials, loads, central-difference integration, keyword decks.
