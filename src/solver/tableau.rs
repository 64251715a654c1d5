//! Butcher tableaux (to be implemented).
