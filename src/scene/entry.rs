//! Deserialising `Name(param: value, ...)` entries through the [`SystemRegistry`].
//!
//! RON reads `Sense(angle_deg: 45.0)` as an enum variant named `Sense` holding a struct; with
//! the `unwrap_variant_newtypes` extension the struct's own parentheses are implied. We read the
//! variant name, look it up in the registry (set for the duration of one parse), and deserialise
//! the parameters into the registered type from the same RON parser, so unknown fields, wrong
//! types and out-of-range values are all reported at their line and column.

use crate::sim::registry::{DynSpawner, DynSystem, Entry, SystemRegistry, suggest};
use serde::de::{self, DeserializeSeed, Deserializer, EnumAccess, VariantAccess, Visitor};
use std::cell::RefCell;
use std::fmt;
use std::sync::Arc;

thread_local! {
    static REGISTRY: RefCell<Option<Arc<SystemRegistry>>> = const { RefCell::new(None) };
}

/// Makes `registry` the one entries resolve against while `f` runs on this thread.
pub(crate) fn with_registry<R>(registry: Arc<SystemRegistry>, f: impl FnOnce() -> R) -> R {
    struct Reset(Option<Arc<SystemRegistry>>);
    impl Drop for Reset {
        fn drop(&mut self) {
            REGISTRY.with(|r| *r.borrow_mut() = self.0.take());
        }
    }
    let prev = REGISTRY.with(|r| r.borrow_mut().replace(registry));
    let _reset = Reset(prev);
    f()
}

fn current_registry<E: de::Error>() -> Result<Arc<SystemRegistry>, E> {
    REGISTRY.with(|r| r.borrow().clone()).ok_or_else(|| {
        E::custom("scene entries can only be parsed through Simulation (no registry set)")
    })
}

/// A behaviour entry of a stage's `systems` list.
#[derive(Debug)]
pub struct SystemEntry(pub Box<dyn DynSystem>);

/// An entry of a stage's `spawn` list.
#[derive(Debug)]
pub struct SpawnEntry(pub Box<dyn DynSpawner>);

struct Name;
impl<'de> DeserializeSeed<'de> for Name {
    type Value = String;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<String, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = String;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a system name")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<String, E> {
                Ok(v.to_string())
            }
        }
        d.deserialize_identifier(V)
    }
}

struct Params<'a, T: ?Sized>(&'a Entry<T>);
impl<'de, T: ?Sized> DeserializeSeed<'de> for Params<'_, T> {
    type Value = Box<T>;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Box<T>, D::Error> {
        let mut erased = <dyn erased_serde::Deserializer>::erase(d);
        (self.0.parse)(&mut erased).map_err(de::Error::custom)
    }
}

fn unknown(kind: &str, name: &str, names: Vec<&str>) -> String {
    let hint = suggest(name, names.iter().copied())
        .map(|s| format!("; did you mean `{s}`?"))
        .unwrap_or_default();
    format!(
        "unknown {kind} `{name}`{hint} (known: {}; `deep-trails list-systems` documents them)",
        names.join(", ")
    )
}

macro_rules! entry_deserialize {
    ($ty:ident, $kind:literal, $lookup:ident, $list:ident) => {
        impl<'de> serde::Deserialize<'de> for $ty {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct V;
                impl<'de> Visitor<'de> for V {
                    type Value = $ty;
                    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                        f.write_str(concat!("a ", $kind, " entry such as `Name(param: value)`"))
                    }
                    fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<$ty, A::Error> {
                        let registry = current_registry::<A::Error>()?;
                        let (name, variant) = data.variant_seed(Name)?;
                        let Some(entry) = registry.$lookup(&name) else {
                            let names = registry.$list().map(|e| e.name).collect();
                            return Err(de::Error::custom(unknown($kind, &name, names)));
                        };
                        let value = variant.newtype_variant_seed(Params(entry))?;
                        Ok($ty(value))
                    }
                }
                d.deserialize_enum(stringify!($ty), &[], V)
            }
        }
    };
}

entry_deserialize!(SystemEntry, "system", system, systems);
entry_deserialize!(SpawnEntry, "spawner", spawner, spawners);
