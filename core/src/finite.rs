//! The rule that a success reports only finite numbers: [`check`] walks any serialisable value
//! and names the first field that holds NaN or ±∞ (serde_json would write it as `null` silently).

use serde::ser::{self, Serialize};

use crate::error::{CoreError, Result};

/// `Ok` when every number in `value` is finite; otherwise an error naming `what` and the field's
/// path (`energy.joint_torques[2]`).
pub fn check<T: Serialize + ?Sized>(value: &T, what: &str) -> Result<()> {
    let mut w = Walker { path: Vec::new() };
    match value.serialize(&mut w) {
        Ok(()) => Ok(()),
        Err(NonFinite(path, v)) => Err(CoreError::NonFinite {
            what: what.to_string(),
            field: if path.is_empty() { "the result".to_string() } else { path },
            value: v,
        }),
    }
}

/// `Ok` when every named number is finite (for results that are plain numbers).
pub fn check_numbers(what: &str, values: &[(&str, f64)]) -> Result<()> {
    match values.iter().find(|(_, v)| !v.is_finite()) {
        None => Ok(()),
        Some((name, v)) => Err(CoreError::NonFinite { what: what.to_string(), field: name.to_string(), value: *v }),
    }
}

/// `serialize_with` for a number that is unknown by design where it is NaN (a standard error
/// of a parameter that cannot be identified): written as `null`, explicitly, so [`check`] passes.
pub fn nan_as_null<S: ser::Serializer>(v: &f64, s: S) -> std::result::Result<S::Ok, S::Error> {
    if v.is_finite() { s.serialize_some(v) } else { s.serialize_none() }
}

/// [`nan_as_null`] for each element.
pub fn nans_as_null<S: ser::Serializer>(v: &[f64], s: S) -> std::result::Result<S::Ok, S::Error> {
    use ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(v.len()))?;
    for x in v {
        seq.serialize_element(&x.is_finite().then_some(*x))?;
    }
    seq.end()
}

/// The reverse of [`nan_as_null`]: `null` reads back as NaN.
pub fn null_as_nan<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    let v: Option<f64> = serde::Deserialize::deserialize(d)?;
    Ok(v.unwrap_or(f64::NAN))
}

/// The reverse of [`nans_as_null`].
pub fn nulls_as_nan<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Vec<f64>, D::Error> {
    let v: Vec<Option<f64>> = serde::Deserialize::deserialize(d)?;
    Ok(v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
}

#[derive(Debug)]
struct NonFinite(String, f64);

impl std::fmt::Display for NonFinite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} is {}", self.0, self.1)
    }
}

impl std::error::Error for NonFinite {}

impl ser::Error for NonFinite {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        NonFinite(msg.to_string(), f64::NAN)
    }
}

/// A serializer that only looks at numbers, keeping the path to them.
struct Walker {
    path: Vec<String>,
}

impl Walker {
    fn here(&self) -> String {
        let mut s = String::new();
        for p in &self.path {
            if p.starts_with('[') || s.is_empty() {
                s.push_str(p);
            } else {
                s.push('.');
                s.push_str(p);
            }
        }
        s
    }

    fn float(&self, v: f64) -> std::result::Result<(), NonFinite> {
        if v.is_finite() { Ok(()) } else { Err(NonFinite(self.here(), v)) }
    }

    fn nested<T: Serialize + ?Sized>(&mut self, key: String, v: &T) -> std::result::Result<(), NonFinite> {
        self.path.push(key);
        let r = v.serialize(&mut *self);
        self.path.pop();
        r
    }
}

/// Sequences and maps: each element under its index or key.
struct Compound<'a> {
    w: &'a mut Walker,
    index: usize,
    key: Option<String>,
}

type R = std::result::Result<(), NonFinite>;

fn compound(w: &mut Walker) -> Compound<'_> {
    Compound { w, index: 0, key: None }
}

/// Values that hold no number: nothing to check.
macro_rules! ignored {
    ($($method:ident: $t:ty),*) => {$(
        fn $method(self, _: $t) -> R {
            Ok(())
        }
    )*};
}

impl<'a> ser::Serializer for &'a mut Walker {
    type Ok = ();
    type Error = NonFinite;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ignored!(
        serialize_bool: bool,
        serialize_i8: i8,
        serialize_i16: i16,
        serialize_i32: i32,
        serialize_i64: i64,
        serialize_u8: u8,
        serialize_u16: u16,
        serialize_u32: u32,
        serialize_u64: u64,
        serialize_char: char,
        serialize_str: &str,
        serialize_bytes: &[u8]
    );
    fn serialize_f32(self, v: f32) -> R {
        self.float(v as f64)
    }
    fn serialize_f64(self, v: f64) -> R {
        self.float(v)
    }
    fn serialize_none(self) -> R {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> R {
        v.serialize(self)
    }
    fn serialize_unit(self) -> R {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> R {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> R {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, v: &T) -> R {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(self, _: &'static str, _: u32, var: &'static str, v: &T) -> R {
        self.nested(var.to_string(), v)
    }
    fn serialize_seq(self, _: Option<usize>) -> std::result::Result<Compound<'a>, NonFinite> {
        Ok(compound(self))
    }
    fn serialize_tuple(self, _: usize) -> std::result::Result<Compound<'a>, NonFinite> {
        Ok(compound(self))
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> std::result::Result<Compound<'a>, NonFinite> {
        Ok(compound(self))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'a>, NonFinite> {
        Ok(compound(self))
    }
    fn serialize_map(self, _: Option<usize>) -> std::result::Result<Compound<'a>, NonFinite> {
        Ok(compound(self))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> std::result::Result<Compound<'a>, NonFinite> {
        Ok(compound(self))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'a>, NonFinite> {
        Ok(compound(self))
    }
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> R {
        let key = format!("[{}]", self.index);
        self.index += 1;
        self.w.nested(key, v)
    }
    fn field<T: Serialize + ?Sized>(&mut self, key: &str, v: &T) -> R {
        self.w.nested(key.to_string(), v)
    }
}

macro_rules! seq_like {
    ($($tr:ident :: $method:ident),*) => {$(
        impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = NonFinite;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> R {
                self.element(v)
            }
            fn end(self) -> R {
                Ok(())
            }
        }
    )*};
}
seq_like!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

macro_rules! struct_like {
    ($($tr:ident),*) => {$(
        impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = NonFinite;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> R {
                self.field(key, v)
            }
            fn end(self) -> R {
                Ok(())
            }
        }
    )*};
}
struct_like!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> R {
        // Keys are names (strings); a numeric key is shown as it is.
        self.key = Some(
            serde_json::to_value(k).map_or_else(|_| "?".into(), |v| v.as_str().map_or(v.to_string(), str::to_string)),
        );
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> R {
        let key = self.key.take().unwrap_or_else(|| "?".into());
        self.field(&key, v)
    }
    fn end(self) -> R {
        Ok(())
    }
}

/// Whether `a` and `b` are the same number to round-off (relative 1e-9, absolute 1e-12 near
/// zero): the one rule by which a value "did not change" or "is on its relation".
pub fn same_to_round_off(a: f64, b: f64) -> bool {
    a.is_finite() && b.is_finite() && (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-3)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;
    use std::collections::BTreeMap;

    #[derive(Serialize)]
    struct Inner {
        xs: Vec<f64>,
        named: BTreeMap<String, f64>,
        maybe: Option<f64>,
    }

    #[derive(Serialize)]
    struct Outer {
        a: f64,
        inner: Inner,
        pair: (f64, f64),
    }

    #[test]
    fn names_the_first_non_finite_field() {
        let mut named = BTreeMap::new();
        named.insert("k1".to_string(), 1.0);
        let ok = Outer { a: 1.0, inner: Inner { xs: vec![1.0, 2.0], named, maybe: None }, pair: (1.0, 2.0) };
        assert!(check(&ok, "x").is_ok());
        let mut bad = ok;
        bad.inner.xs[1] = f64::NAN;
        let e = check(&bad, "energy").unwrap_err().to_string();
        assert!(e.contains("inner.xs[1]") && e.contains("energy"), "{e}");
        bad.inner.xs[1] = 0.0;
        bad.inner.named.insert("k2".into(), f64::INFINITY);
        let e = check(&bad, "solve").unwrap_err().to_string();
        assert!(e.contains("inner.named.k2"), "{e}");
        bad.inner.named.remove("k2");
        bad.pair.1 = f64::NEG_INFINITY;
        assert!(check(&bad, "t").unwrap_err().to_string().contains("pair[1]"));
        assert!(
            check_numbers("arm", &[("upper", 1.0), ("lower", f64::NAN)]).unwrap_err().to_string().contains("lower")
        );
    }
}
