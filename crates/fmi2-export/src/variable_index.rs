//! The variables by value reference, for every fmi2Get and fmi2Set.
//!
//! For each type family (Real; Integer with Enumeration; Boolean; String) and value
//! reference, the variable that the variable table's [`lookup`] finds (the first of
//! that family in declaration order), of any causality. A host sets the inputs and
//! reads the outputs at every communication point, and a co-simulation observer
//! (OSP libcosim's) reads every variable of every type: a value reference below
//! [`DENSE_LIMIT`] is found by one indexed load (a table per family, as long as its
//! largest such value reference), any other by a binary search among the few above
//! it. (The table's linear search took most of a read of the gear's 23 outputs, and
//! a binary search over the outputs still half of it.) A value reference the index
//! does not know is left to the lookup, which names what is wrong with it.
//! (Answering the lookup's `Result` itself made a read of the 23 outputs a fifth
//! slower than this `Option`: 0.23 → 0.30 µs.)

use crate::abi::fmi2ValueReference;
use crate::variables::{VariableInfo, VariableType};

/// Value references below this are indexed directly (a family's table then takes at
/// most 32 KiB).
pub(crate) const DENSE_LIMIT: fmi2ValueReference = 4096;

/// A model's variable table, indexed by family and value reference.
#[derive(Debug)]
pub(crate) struct VariableIndex {
    real: ByReference,
    /// Integers and Enumerations.
    integer: ByReference,
    boolean: ByReference,
    string: ByReference,
}

/// The variables of one family, by value reference.
#[derive(Debug)]
struct ByReference {
    /// At `vr`: the variable of value reference `vr`, for `vr` up to the family's
    /// largest value reference under [`DENSE_LIMIT`].
    dense: Box<[Option<&'static VariableInfo>]>,
    /// The family's variables of value references from [`DENSE_LIMIT`] on, sorted.
    sparse: Box<[(fmi2ValueReference, &'static VariableInfo)]>,
}

impl VariableIndex {
    pub(crate) fn new(variables: &'static [VariableInfo]) -> VariableIndex {
        VariableIndex {
            real: ByReference::new(variables, VariableType::Real),
            integer: ByReference::new(variables, VariableType::Integer),
            boolean: ByReference::new(variables, VariableType::Boolean),
            string: ByReference::new(variables, VariableType::String),
        }
    }

    /// The variable that `lookup(variables, access, vr)` finds, if it finds one
    /// (`None` exactly where the lookup refuses `vr`).
    #[inline]
    pub(crate) fn get(
        &self,
        access: VariableType,
        vr: fmi2ValueReference,
    ) -> Option<&'static VariableInfo> {
        let family = match access {
            VariableType::Real => &self.real,
            VariableType::Integer | VariableType::Enumeration => &self.integer,
            VariableType::Boolean => &self.boolean,
            VariableType::String => &self.string,
        };
        family.get(vr)
    }
}

impl ByReference {
    fn new(variables: &'static [VariableInfo], family: VariableType) -> ByReference {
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
        ByReference {
            dense: dense.into_boxed_slice(),
            sparse: found[split..].into(),
        }
    }

    /// The family's variable of value reference `vr`, if there is one.
    #[inline]
    fn get(&self, vr: fmi2ValueReference) -> Option<&'static VariableInfo> {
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
    static TABLE: [VariableInfo; 17] = [
        variable("p", VariableType::Real, 0, Causality::Parameter),
        variable("p_alias_out", VariableType::Real, 0, Causality::Output),
        variable("y", VariableType::Real, 1, Causality::Output),
        variable("y_alias_in", VariableType::Real, 1, Causality::Input),
        variable("n", VariableType::Integer, 2, Causality::Output),
        variable("c", VariableType::Real, 2, Causality::CalculatedParameter),
        variable("e", VariableType::Enumeration, 3, Causality::Output),
        variable("b", VariableType::Boolean, 3, Causality::Parameter),
        variable("s", VariableType::String, 3, Causality::Parameter),
        variable("z", VariableType::Real, 7, Causality::Output),
        variable("u", VariableType::Real, 9, Causality::Input),
        variable("n_alias_e", VariableType::Enumeration, 2, Causality::Input),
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
            VariableType::Integer,
            70_000,
            Causality::CalculatedParameter,
        ),
        variable("far_real", VariableType::Real, 70_000, Causality::Output),
        variable("top", VariableType::Boolean, u32::MAX, Causality::Output),
    ];

    /// For every family, the index finds exactly the variable the lookup finds,
    /// and nothing where the lookup refuses the value reference.
    #[test]
    fn the_index_agrees_with_the_lookup() {
        let check = |table: &'static [VariableInfo], references: &[u32]| {
            let index = VariableIndex::new(table);
            for access in VariableType::ALL {
                for &r in references {
                    assert_eq!(
                        index.get(access, r).map(|v| v.name),
                        lookup(table, access, r).ok().map(|v| v.name),
                        "{} vr {r}",
                        access.name()
                    );
                }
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
        let names = |family: &ByReference| -> Vec<&str> {
            let dense = family.dense.iter().flatten().map(|v| v.name);
            dense
                .chain(family.sparse.iter().map(|(_, v)| v.name))
                .collect()
        };
        let index = check(&TABLE, &references);
        let (real, integer, boolean, string) =
            (&index.real, &index.integer, &index.boolean, &index.string);
        assert_eq!(real.dense.len(), DENSE_LIMIT as usize);
        assert_eq!(
            names(real),
            [
                "p",
                "y",
                "c",
                "z",
                "u",
                "last_dense",
                "first_sparse",
                "far_real"
            ]
        );
        assert_eq!(real.sparse.len(), 2);
        // An Enumeration is found by the Integer functions; the first of a value
        // reference wins.
        assert_eq!(names(integer), ["n", "e", "far"]);
        assert_eq!((integer.dense.len(), integer.sparse.len()), (4, 1));
        assert_eq!(names(boolean), ["b", "top"]);
        assert_eq!(names(string), ["s"]);
        // Only small value references: each table ends at its family's largest.
        let index = check(&TABLE[..11], &references);
        assert_eq!(index.real.dense.len(), 10);
        let families = [&index.real, &index.integer, &index.boolean, &index.string];
        assert!(families.iter().all(|f| f.sparse.is_empty()));
        // No Reals at all.
        let index = check(&TABLE[4..5], &references);
        assert!(index.real.dense.is_empty() && index.real.sparse.is_empty());
    }
}
