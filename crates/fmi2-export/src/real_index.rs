//! The Real variables by value reference, for fmi2GetReal and fmi2SetReal.
//!
//! For each value reference, the variable that the variable table's lookup finds
//! for a Real access (the first variable of the Real type family in declaration
//! order), of any causality. A host sets the inputs and reads the outputs at every
//! communication point: a value reference below [`DENSE_LIMIT`] is found by one
//! indexed load (a table as long as the largest such value reference of a Real), any
//! other by a binary search among the few Reals above it. (The table's linear
//! search took most of a read of the gear's 23 outputs, and a binary search over
//! the outputs still half of it.) A value reference the index does not know is left
//! to the lookup, which names what is wrong with it.

use crate::abi::fmi2ValueReference;
use crate::variables::{VariableInfo, VariableType};

/// Value references below this are indexed directly (the table then takes at most
/// 32 KiB).
pub(crate) const DENSE_LIMIT: fmi2ValueReference = 4096;

/// The Real variables of a model's variable table, by value reference.
#[derive(Debug)]
pub(crate) struct RealIndex {
    /// At `vr`: the Real of value reference `vr`, for `vr` up to the largest value
    /// reference of a Real under [`DENSE_LIMIT`].
    dense: Box<[Option<&'static VariableInfo>]>,
    /// The Reals of value references from [`DENSE_LIMIT`] on, sorted.
    sparse: Box<[(fmi2ValueReference, &'static VariableInfo)]>,
}

impl RealIndex {
    pub(crate) fn new(variables: &'static [VariableInfo]) -> RealIndex {
        let family = VariableType::Real.access();
        let mut found: Vec<(fmi2ValueReference, &'static VariableInfo)> = Vec::new();
        for v in variables {
            if v.var_type.access() == family && !found.iter().any(|(r, _)| *r == v.value_reference)
            {
                found.push((v.value_reference, v));
            }
        }
        found.sort_by_key(|(r, _)| *r);
        let split = found.partition_point(|(r, _)| *r < DENSE_LIMIT);
        let length = found[..split].last().map_or(0, |(r, _)| *r as usize + 1);
        let mut dense = vec![None; length];
        for (r, v) in &found[..split] {
            dense[*r as usize] = Some(*v);
        }
        RealIndex {
            dense: dense.into_boxed_slice(),
            sparse: found[split..].into(),
        }
    }

    /// The Real of value reference `vr`: `lookup(variables, Real, vr)` where that
    /// finds one.
    #[inline]
    pub(crate) fn get(&self, vr: fmi2ValueReference) -> Option<&'static VariableInfo> {
        match self.dense.get(vr as usize) {
            Some(result) => *result,
            None if vr < DENSE_LIMIT => None,
            None => self
                .sparse
                .binary_search_by_key(&vr, |(r, _)| *r)
                .ok()
                .map(|i| self.sparse[i].1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{lookup, Causality, Variability};

    const fn variable(
        name: &'static str,
        var_type: VariableType,
        value_reference: u32,
        causality: Causality,
    ) -> VariableInfo {
        VariableInfo {
            name,
            var_type,
            value_reference,
            index: 0,
            causality,
            variability: Variability::Continuous,
            initial: None,
            start: None,
            declared_type: None,
            min: None,
            max: None,
            codes: &[],
            unit: None,
            display_unit: None,
            description: "",
        }
    }

    /// Value references shared across types and between aliases, outputs before and
    /// after other causalities, on both sides of the dense limit and at its edges.
    static TABLE: [VariableInfo; 13] = [
        variable("p", VariableType::Real, 0, Causality::Parameter),
        variable("p_alias_out", VariableType::Real, 0, Causality::Output),
        variable("y", VariableType::Real, 1, Causality::Output),
        variable("y_alias_in", VariableType::Real, 1, Causality::Input),
        variable("n", VariableType::Integer, 2, Causality::Output),
        variable("c", VariableType::Real, 2, Causality::CalculatedParameter),
        variable("e", VariableType::Enumeration, 3, Causality::Output),
        variable("z", VariableType::Real, 7, Causality::Output),
        variable("u", VariableType::Real, 9, Causality::Input),
        variable(
            "last_dense",
            VariableType::Real,
            DENSE_LIMIT - 1,
            Causality::Output,
        ),
        variable(
            "first_sparse",
            VariableType::Real,
            DENSE_LIMIT,
            Causality::Output,
        ),
        variable(
            "far",
            VariableType::Real,
            70_000,
            Causality::CalculatedParameter,
        ),
        variable("top", VariableType::Real, u32::MAX, Causality::Output),
    ];

    /// The index finds exactly the variables that the lookup of a Real finds, and
    /// the same ones.
    #[test]
    fn the_real_index_agrees_with_the_lookup() {
        let check = |table: &'static [VariableInfo], references: &[u32]| {
            let index = RealIndex::new(table);
            for &r in references {
                let expected = lookup(table, VariableType::Real, r).ok();
                assert_eq!(
                    index.get(r).map(|v| v.name),
                    expected.map(|v| v.name),
                    "vr {r}"
                );
            }
            index
        };
        let mut references: Vec<u32> = (0..12).collect();
        references.extend([
            DENSE_LIMIT - 2,
            DENSE_LIMIT - 1,
            DENSE_LIMIT,
            DENSE_LIMIT + 1,
            69_999,
            70_000,
            70_001,
            u32::MAX - 1,
            u32::MAX,
        ]);
        let index = check(&TABLE, &references);
        assert_eq!(index.dense.len(), DENSE_LIMIT as usize);
        let sparse: Vec<_> = index.sparse.iter().map(|(_, v)| v.name).collect();
        assert_eq!(sparse, ["first_sparse", "far", "top"]);
        // Only small value references: the table ends at the largest Real.
        let index = check(&TABLE[..9], &references);
        assert_eq!(index.dense.len(), 10);
        assert!(index.sparse.is_empty());
        // No Reals at all.
        let index = check(&TABLE[4..5], &references);
        assert!(index.dense.is_empty() && index.sparse.is_empty());
    }
}
