//! Weibull parameters from the wind's mean and variance (to be completed).
