//! The project file: one pretty-printed JSON document `*.poise.json`,
//! `{"format": "poise-project", "version": 2, ...}` (version 1 lacked `spring_coils`; it loads).
//!
//! Loading checks the format tag and the version first: files from a newer Poise are refused
//! with a message saying so, older versions are migrated step by step. Field names that were
//! renamed keep loading through serde aliases. Saving writes a temporary file beside the target
//! and renames it over the old one, so a crash never leaves a half-written project.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::bands::material::{Material, SpringBands};
use crate::error::{CoreError, Result};
use crate::io::fs::{atomic_write, read_regular_file};
use crate::linkage::model::{Design, Linkage, SpringPair};
use crate::linkage::param::Param;
use crate::linkage::pose::Workspace;
use crate::subdivision::spec::{Limb, SubdivisionSpec};

/// The `format` tag of a project file.
pub const PROJECT_FORMAT: &str = "poise-project";
/// The version this build writes.
pub const PROJECT_VERSION: u32 = 2;

/// A Poise project, as stored on disk.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Project {
    pub format: String,
    pub version: u32,
    #[serde(default)]
    pub name: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    pub linkage: LinkageSpec,
    /// Band materials: characterised bands with their test data embedded.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub materials: Vec<Material>,
    /// Springs of the linkage made of band materials.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub spring_bands: Vec<SpringBands>,
    /// Springs of the linkage made of steel springs behind a wire and pulley (version 2). A
    /// spring is realised as bands or as a steel spring, not both.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub spring_coils: Vec<crate::coil::fit::SpringCoil>,
    /// Wire materials of the project's own, beside the bundled ones ([`crate::coil::wires`]),
    /// for its steel springs and its subdivisions' steel physical springs (version 2).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wires: Vec<crate::coil::Wire>,
    /// An arm-support project: the arm's own parameters and the test rig (the linkage above is
    /// the same design as a general linkage).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<ArmSpec>,
    /// Subdivided springs: how each is made of physical springs.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub subdivisions: Vec<SubdivisionSpec>,
    /// The limb as capsules on the links (for the subdivisions' clearance).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub limbs: Vec<Limb>,
    /// The joint workspace the subdivisions are checked over, and their reference pose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workspace: Option<Workspace>,
}

/// The arm-support part of a project.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmSpec {
    /// `f`, `k`, `b`, `c`, `d`, `L`, `s1`, `s2`, `m1`, `m2`, `g`, `alpha` (SI, rad).
    #[serde(deserialize_with = "strict_map")]
    pub parameters: BTreeMap<String, f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rig: Option<crate::arm::design::Rig>,
    /// The device's own parts that ride on the arm's segments (cuffs, links): added to the
    /// patient's segments when the arm is fitted to a person (issue 26).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub device: Vec<crate::arm::patient::DeviceMass>,
    /// The person the arm was fitted to (`poise patient --out`), and the adjustments used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub patient: Option<crate::arm::patient::FittedTo>,
    /// The frame's travel of its adjustments (d, b, c; SI): given, or written with the first
    /// fit to a patient, so that fitting (which moves L and the lower arm's drawn length) never
    /// moves the travel a later fit is checked against.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty", deserialize_with = "strict_map")]
    pub travel: BTreeMap<String, [f64; 2]>,
}

impl ArmSpec {
    /// The arm's parameters every arm-support project must give (`g` and `alpha` default to
    /// 9.81 m/s² and 0 rad): a missing one is an error naming it, never a silent 0.
    pub const REQUIRED: [&'static str; 10] = ["f", "k", "b", "c", "d", "L", "s1", "s2", "m1", "m2"];

    pub fn design(&self) -> Result<crate::arm::design::ArmDesign> {
        let missing: Vec<&str> = Self::REQUIRED.iter().copied().filter(|n| !self.parameters.contains_key(*n)).collect();
        if !missing.is_empty() {
            return Err(CoreError::Arm(format!(
                "the arm's parameters lack {} (an arm support needs {})",
                missing.join(", "),
                Self::REQUIRED.join(", ")
            )));
        }
        let mut a = crate::arm::design::ArmDesign::default();
        for (n, v) in &self.parameters {
            a.set(n.parse()?, *v)?;
        }
        Ok(a)
    }
}

/// The linkage part of a project.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkageSpec {
    /// Number of links, link 1 the fixed world.
    #[serde(alias = "n_links")]
    pub links: usize,
    pub springs: Vec<SpringSpec>,
    /// Parameter values by name (SI). Parameters not listed are 0, except `g` = 9.81.
    #[serde(default, alias = "values", deserialize_with = "strict_map")]
    pub parameters: BTreeMap<String, f64>,
    /// The parameters the design solves for.
    #[serde(default)]
    pub unknowns: Vec<String>,
}

/// One spring of the linkage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringSpec {
    pub from: usize,
    pub to: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
}

impl Project {
    /// A project holding `design`, storing every parameter that differs from its default.
    pub fn from_design(name: &str, design: &Design, unknowns: &[Param]) -> Project {
        let linkage = design.linkage();
        let parameters = design
            .named_values()
            .into_iter()
            .filter(|(p, v)| *v != p.default_value() || unknowns.contains(p))
            .map(|(p, v)| (p.to_string(), v))
            .collect();
        Project {
            format: PROJECT_FORMAT.to_string(),
            version: PROJECT_VERSION,
            name: name.to_string(),
            description: String::new(),
            linkage: LinkageSpec {
                links: linkage.links(),
                springs: linkage.springs().iter().map(|s| SpringSpec { from: s.from, to: s.to, label: None }).collect(),
                parameters,
                unknowns: unknowns.iter().map(|p| p.to_string()).collect(),
            },
            materials: Vec::new(),
            spring_bands: Vec::new(),
            spring_coils: Vec::new(),
            wires: Vec::new(),
            arm: None,
            subdivisions: Vec::new(),
            limbs: Vec::new(),
            workspace: None,
        }
    }

    /// The validated linkage.
    pub fn linkage(&self) -> Result<Linkage> {
        Linkage::new(
            self.linkage.links,
            self.linkage.springs.iter().map(|s| SpringPair { from: s.from, to: s.to }).collect(),
        )
    }

    /// The design: the linkage with its parameter values (validated).
    pub fn design(&self) -> Result<Design> {
        let mut d = Design::new(self.linkage()?);
        for (name, &v) in &self.linkage.parameters {
            d.set_named(name, v)?;
        }
        Ok(d)
    }

    /// The design's unknowns (validated against the linkage).
    pub fn unknowns(&self) -> Result<Vec<Param>> {
        let l = self.linkage()?;
        let mut out: Vec<Param> = Vec::new();
        for n in &self.linkage.unknowns {
            let p = l.parse_param(n)?;
            if out.contains(&p) {
                return Err(CoreError::DuplicateUnknown(p.to_string()));
            }
            out.push(p);
        }
        Ok(out)
    }

    /// Replaces the linkage and values by `design`, keeping name, description and the rest.
    pub fn set_design(&mut self, design: &Design, unknowns: &[Param]) {
        let fresh = Project::from_design(&self.name, design, unknowns);
        let labels: Vec<Option<String>> = self.linkage.springs.iter().map(|s| s.label.clone()).collect();
        self.linkage = fresh.linkage;
        for (s, l) in self.linkage.springs.iter_mut().zip(labels) {
            s.label = l;
        }
    }

    /// Banded springs name existing springs and materials, with at least one band each; steel
    /// springs name existing springs, once each, and none that is banded.
    pub fn validate_bands(&self) -> Result<()> {
        let springs = self.linkage.springs.len();
        for sb in &self.spring_bands {
            let bad = |why: String| Err(CoreError::Project(format!("spring_bands: spring {}: {why}", sb.spring)));
            if sb.spring == 0 || sb.spring > springs {
                return bad(format!("the model has {springs} springs"));
            }
            if !self.materials.iter().any(|m| m.name == sb.material) {
                return bad(format!("no material named `{}`", sb.material));
            }
            if sb.bands == 0 || !sb.mount_offset_m.is_finite() {
                return bad("needs at least one band and a finite mount offset".into());
            }
        }
        for (i, w) in self.wires.iter().enumerate() {
            w.validate(&self.wires[..i]).map_err(|e| CoreError::Project(format!("wires: {e}")))?;
        }
        let mut seen = Vec::new();
        for c in &self.spring_coils {
            c.validate(springs).map_err(|e| CoreError::Project(format!("spring_coils: {e}")))?;
            if seen.contains(&c.spring) {
                return Err(CoreError::Project(format!("spring_coils: spring {} is given twice", c.spring)));
            }
            if self.spring_bands.iter().any(|b| b.spring == c.spring) {
                return Err(CoreError::Project(format!(
                    "spring {} is realised both as bands and as a steel spring: keep one",
                    c.spring
                )));
            }
            if self.subdivisions.iter().any(|d| d.spring == c.spring) {
                return Err(CoreError::Project(format!(
                    "spring {} is subdivided and realised as one steel spring behind a wire: keep one (a steel \
                     spring realises the spring whole)",
                    c.spring
                )));
            }
            seen.push(c.spring);
        }
        for m in &self.materials {
            m.geometry.validate().map_err(|e| CoreError::Project(format!("material `{}`: {e}", m.name)))?;
            let n = m.record.time_s.len();
            if m.record.length_m.len() != n || m.record.force_n.len() != n {
                return Err(CoreError::Project(format!("material `{}`: its data columns differ in length", m.name)));
            }
        }
        Ok(())
    }

    /// Subdivisions name existing springs (once each) and materials; limbs name existing links;
    /// the workspace fits the linkage.
    pub fn validate_subdivisions(&self) -> Result<()> {
        crate::subdivision::spec::validate_subdivisions(
            &self.subdivisions,
            &self.limbs,
            self.workspace.as_ref(),
            self.linkage.links,
            self.linkage.springs.len(),
            self.stock(),
        )
    }

    /// What its subdivisions' physical springs may be made of: its band materials and its wires.
    pub fn stock(&self) -> crate::subdivision::spec::Stock<'_> {
        crate::subdivision::spec::Stock { materials: &self.materials, wires: &self.wires }
    }

    /// Parses and validates a project document, migrating older versions.
    pub fn from_json_str(text: &str) -> Result<Project> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        // One pass for a well-formed file of this version: an object read straight into the
        // project, which refuses a field given twice (serde's derived structs, and the maps'
        // `strict_map`) and an unknown one. Whatever it refuses, and every other version, goes
        // the full way below, whose messages name the problem.
        if text.trim_start().starts_with('{')
            && let Ok(project) = serde_json::from_str::<Project>(text)
            && project.format == PROJECT_FORMAT
            && (project.version == PROJECT_VERSION || project.version == 1 && project.spring_coils.is_empty())
        {
            // Version 1 differs only by lacking `spring_coils`: read as it is, it is migrated.
            return Project { version: PROJECT_VERSION, ..project }.validated();
        }
        // Read strictly: a key given twice in one object is refused with the key and its line (a
        // plain parse lets the last one silently win). A streaming pass, nothing kept.
        let header =
            serde_json::from_str::<Header>(text).map_err(|e| CoreError::Project(format!("not valid JSON: {e}")))?;
        if !header.object {
            return Err(CoreError::Project("expected a JSON object".into()));
        }
        match header.format.as_ref().and_then(Value::as_str) {
            Some(PROJECT_FORMAT) => {}
            Some(other) => {
                return Err(CoreError::Project(format!("format is \"{other}\", expected \"{PROJECT_FORMAT}\"")));
            }
            None => {
                return Err(CoreError::Project(format!("not a Poise project (no \"format\": \"{PROJECT_FORMAT}\")")));
            }
        }
        let version = header
            .version
            .as_ref()
            .and_then(Value::as_u64)
            .ok_or_else(|| CoreError::Project("missing or malformed \"version\" (a positive integer)".into()))?;
        let malformed = |e: serde_json::Error| CoreError::Project(format!("malformed project: {e}"));
        let project: Project = if version == PROJECT_VERSION as u64 && !header.measurements {
            // The current format, read straight into the project (a project embeds its bands'
            // test data: no tree of values on the way).
            serde_json::from_str(text).map_err(malformed)?
        } else {
            let value: Value =
                serde_json::from_str(text).map_err(|e| CoreError::Project(format!("not valid JSON: {e}")))?;
            let value = migrate(value, version)?;
            let value = drop_measurements(value)?;
            serde_json::from_value(value).map_err(malformed)?
        };
        project.validated()
    }

    /// The project once its parts are checked against each other.
    fn validated(self) -> Result<Project> {
        let project = self;
        project.design()?;
        project.unknowns()?;
        project.validate_bands()?;
        project.validate_subdivisions()?;
        if let Some(a) = &project.arm {
            a.design().map_err(|e| CoreError::Project(format!("arm: {e}")))?;
            if let Some(r) = &a.rig {
                r.validate().map_err(|e| CoreError::Project(format!("arm.rig: {e}")))?;
            }
            for d in &a.device {
                d.validate().map_err(|e| CoreError::Project(format!("arm.device: {e}")))?;
            }
            if let Some(f) = &a.patient {
                f.patient.validate().map_err(|e| CoreError::Project(format!("arm.patient: {e}")))?;
                f.pair().map_err(|e| CoreError::Project(format!("arm.patient: {e}")))?;
            }
            for (n, r) in &a.travel {
                if !(matches!(n.as_str(), "d" | "b" | "c") && r[0].is_finite() && r[1].is_finite() && r[0] <= r[1]) {
                    return Err(CoreError::Project(format!(
                        "arm.travel: `{n}` {r:?}: the adjustments are d, b and c, each [LO, HI] finite with LO ≤ HI"
                    )));
                }
            }
        }
        Ok(project)
    }

    pub fn to_json_string(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).unwrap_or_default();
        s.push('\n');
        s
    }

    /// Reads a project file: a regular file (never a FIFO or a device, which could block or never
    /// end) of at most [`MAX_PROJECT_BYTES`].
    pub fn load(path: &Path) -> Result<Project> {
        let bytes = read_regular_file(path, MAX_PROJECT_BYTES, "a project file")?;
        let text = String::from_utf8(bytes)
            .map_err(|_| CoreError::Project(format!("{} is not UTF-8 text", path.display())))?;
        Project::from_json_str(&text).map_err(|e| match e {
            CoreError::Project(m) => CoreError::Project(format!("{}: {m}", path.display())),
            other => CoreError::Project(format!("{}: {other}", path.display())),
        })
    }

    /// Writes the project atomically: a temporary file in the same folder, flushed to disk,
    /// then renamed over `path`.
    pub fn save(&self, path: &Path) -> Result<()> {
        atomic_write(path, self.to_json_string().as_bytes())
    }
}

/// The parts of a project that hang on springs and links (bands, subdivisions, limbs, the
/// workspace), carried over a structural edit of the linkage.
#[derive(Debug, Clone, PartialEq)]
pub struct FollowedParts {
    pub spring_bands: Vec<SpringBands>,
    pub spring_coils: Vec<crate::coil::fit::SpringCoil>,
    pub subdivisions: Vec<SubdivisionSpec>,
    pub limbs: Vec<Limb>,
    pub workspace: Option<Workspace>,
}

impl Project {
    /// Carries this project's bands, subdivisions, limbs and workspace from the linkage `old` to
    /// `new` after a structural edit: with `removed = Some(j)` spring j was removed (its parts go,
    /// later springs move down by one); otherwise a spring keeps its parts only while it joins the
    /// same links. Limbs on links that no longer exist go; the workspace's ranges and reference
    /// pose take the new number of joints (new joints: a full turn, at 0).
    pub fn follow_structure(&self, old: &Linkage, new: &Linkage, removed: Option<usize>) -> FollowedParts {
        let (os, ns) = (old.springs(), new.springs());
        let follow = |spring: usize| -> Option<usize> {
            match removed {
                Some(j) if spring == j => None,
                Some(j) if spring > j => Some(spring - 1),
                Some(_) => Some(spring),
                None => os.get(spring.wrapping_sub(1)).filter(|s| ns.get(spring - 1) == Some(*s)).map(|_| spring),
            }
        };
        let links = new.links();
        let workspace = self.workspace.clone().map(|mut ws| {
            if !ws.joint_ranges_rad.is_empty() {
                ws.joint_ranges_rad.resize(links - 1, [-std::f64::consts::PI, std::f64::consts::PI]);
            }
            if !ws.reference_pose_rad.is_empty() {
                ws.reference_pose_rad.resize(links - 1, 0.0);
            }
            ws
        });
        FollowedParts {
            spring_bands: self
                .spring_bands
                .iter()
                .filter_map(|b| follow(b.spring).map(|spring| SpringBands { spring, ..b.clone() }))
                .collect(),
            spring_coils: self
                .spring_coils
                .iter()
                .filter_map(|c| follow(c.spring).map(|spring| crate::coil::fit::SpringCoil { spring, ..c.clone() }))
                .collect(),
            subdivisions: self
                .subdivisions
                .iter()
                .filter_map(|s| follow(s.spring).map(|spring| SubdivisionSpec { spring, ..s.clone() }))
                .collect(),
            limbs: self.limbs.iter().filter(|l| l.link <= links).cloned().collect(),
            workspace,
        }
    }
}

/// Version-1 files had a `measurements` list that Poise never wrote nor read (rig readings are
/// imported from their own files in the Measurements tab). An empty one is dropped on load; one
/// with entries is refused by name, since loading it would silently lose them.
fn drop_measurements(mut value: Value) -> Result<Value> {
    if let Some(obj) = value.as_object_mut()
        && let Some(m) = obj.remove("measurements")
    {
        let empty = m.is_null() || m.as_array().is_some_and(Vec::is_empty);
        if !empty {
            return Err(CoreError::Project(
                "\"measurements\" holds entries, but project files do not store rig readings: Poise never read \
                 them; keep them in their own file, import it as rig readings, and delete the field"
                    .into(),
            ));
        }
    }
    Ok(value)
}

/// Brings an older document up to [`PROJECT_VERSION`]. Each step rewrites one version into the
/// next.
fn migrate(mut value: Value, version: u64) -> Result<Value> {
    match version {
        v if v == PROJECT_VERSION as u64 => Ok(value),
        // Version 2 added `spring_coils` (steel springs); a version-1 file has none.
        1 => {
            if let Some(o) = value.as_object_mut() {
                o.insert("version".into(), Value::from(2));
            }
            migrate(value, 2)
        }
        v if v > PROJECT_VERSION as u64 => Err(CoreError::Project(format!(
            "version {v} was written by a newer Poise; this build reads versions up to {PROJECT_VERSION}"
        ))),
        v => Err(CoreError::Project(format!("version {v} is not a Poise project version (versions start at 1)"))),
    }
}

/// A map of a project file read strictly: a key given twice is refused (a plain map lets the
/// last one win), for `#[serde(deserialize_with)]`.
pub(crate) fn strict_map<'de, D, V>(d: D) -> std::result::Result<BTreeMap<String, V>, D::Error>
where
    D: serde::Deserializer<'de>,
    V: Deserialize<'de>,
{
    struct Strict<V>(std::marker::PhantomData<V>);
    impl<'de, V: Deserialize<'de>> serde::de::Visitor<'de> for Strict<V> {
        type Value = BTreeMap<String, V>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("an object")
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> std::result::Result<Self::Value, A::Error> {
            let mut out = BTreeMap::new();
            while let Some(k) = map.next_key::<String>()? {
                let v = map.next_value()?;
                if out.contains_key(&k) {
                    return Err(serde::de::Error::custom(format!("the key \"{k}\" is given twice in one object")));
                }
                out.insert(k, v);
            }
            Ok(out)
        }
    }
    d.deserialize_map(Strict(std::marker::PhantomData))
}

/// What a project file says of itself before it is read (its format, its version, and whether
/// it has the old `measurements` field, which only the migration path removes), found in the
/// pass that checks every object's keys for repeats.
#[derive(Default)]
struct Header {
    object: bool,
    format: Option<Value>,
    version: Option<Value>,
    measurements: bool,
}

impl<'de> Deserialize<'de> for Header {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Top;
        impl<'de> serde::de::Visitor<'de> for Top {
            type Value = Header;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a JSON value")
            }
            fn visit_bool<E>(self, _: bool) -> std::result::Result<Header, E> {
                Ok(Header::default())
            }
            fn visit_i64<E>(self, _: i64) -> std::result::Result<Header, E> {
                Ok(Header::default())
            }
            fn visit_u64<E>(self, _: u64) -> std::result::Result<Header, E> {
                Ok(Header::default())
            }
            fn visit_f64<E>(self, _: f64) -> std::result::Result<Header, E> {
                Ok(Header::default())
            }
            fn visit_str<E>(self, _: &str) -> std::result::Result<Header, E> {
                Ok(Header::default())
            }
            fn visit_unit<E>(self) -> std::result::Result<Header, E> {
                Ok(Header::default())
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, seq: A) -> std::result::Result<Header, A::Error> {
                serde::de::Visitor::visit_seq(NoRepeatsVisitor, seq).map(|_| Header::default())
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> std::result::Result<Header, A::Error> {
                let mut h = Header { object: true, ..Header::default() };
                let mut keys = std::collections::HashSet::new();
                while let Some(k) = map.next_key::<String>()? {
                    if keys.contains(&k) {
                        return Err(serde::de::Error::custom(format!("the key \"{k}\" is given twice in one object")));
                    }
                    match k.as_str() {
                        "format" => h.format = Some(map.next_value()?),
                        "version" => h.version = Some(map.next_value()?),
                        "measurements" => {
                            map.next_value::<NoRepeats>()?;
                            h.measurements = true;
                        }
                        _ => {
                            map.next_value::<NoRepeats>()?;
                        }
                    }
                    keys.insert(k);
                }
                Ok(h)
            }
        }
        d.deserialize_any(Top)
    }
}

/// A JSON value read with every object's keys checked for repeats, and nothing kept.
struct NoRepeats;

impl<'de> Deserialize<'de> for NoRepeats {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(NoRepeatsVisitor)
    }
}

struct NoRepeatsVisitor;

impl<'de> serde::de::Visitor<'de> for NoRepeatsVisitor {
    type Value = NoRepeats;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E>(self, _: bool) -> std::result::Result<NoRepeats, E> {
        Ok(NoRepeats)
    }
    fn visit_i64<E>(self, _: i64) -> std::result::Result<NoRepeats, E> {
        Ok(NoRepeats)
    }
    fn visit_u64<E>(self, _: u64) -> std::result::Result<NoRepeats, E> {
        Ok(NoRepeats)
    }
    fn visit_f64<E>(self, _: f64) -> std::result::Result<NoRepeats, E> {
        Ok(NoRepeats)
    }
    fn visit_str<E>(self, _: &str) -> std::result::Result<NoRepeats, E> {
        Ok(NoRepeats)
    }
    fn visit_unit<E>(self) -> std::result::Result<NoRepeats, E> {
        Ok(NoRepeats)
    }
    fn visit_none<E>(self) -> std::result::Result<NoRepeats, E> {
        Ok(NoRepeats)
    }
    fn visit_some<D: serde::Deserializer<'de>>(self, d: D) -> std::result::Result<NoRepeats, D::Error> {
        NoRepeats::deserialize(d)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<NoRepeats, A::Error> {
        while seq.next_element::<NoRepeats>()?.is_some() {}
        Ok(NoRepeats)
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> std::result::Result<NoRepeats, A::Error> {
        let mut keys = std::collections::HashSet::new();
        while let Some(k) = map.next_key::<String>()? {
            if keys.contains(&k) {
                return Err(serde::de::Error::custom(format!("the key \"{k}\" is given twice in one object")));
            }
            map.next_value::<NoRepeats>()?;
            keys.insert(k);
        }
        Ok(NoRepeats)
    }
}

/// The largest project file read (a project embeds its bands' test data).
pub const MAX_PROJECT_BYTES: u64 = 256 << 20;

#[cfg(test)]
mod tests {
    use super::*;

    fn example_text() -> String {
        crate::io::examples::example("arm-support").unwrap().to_json_string()
    }

    /// Issue 21 §4: a key given twice is refused with the key and its line, at any depth.
    #[test]
    fn duplicate_keys_are_refused_with_the_key_and_line() {
        let text = example_text().replacen("\"L2\": 0.287,", "\"L2\": 0.287,\n      \"L2\": -5,", 1);
        let e = Project::from_json_str(&text).unwrap_err().to_string();
        assert!(e.contains("\"L2\" is given twice") && e.contains("line"), "{e}");
        let text = example_text().replacen("\"links\": 3,", "\"links\": 3,\n    \"links\": 4,", 1);
        let e = Project::from_json_str(&text).unwrap_err().to_string();
        assert!(e.contains("\"links\" is given twice"), "{e}");
        // In the arm's parameters, a map (the one-pass reader's strict map refuses it too).
        let text = example_text().replacen("\"k\": 480.0,", "\"k\": 480.0,\n      \"k\": 1.0,", 1);
        assert_ne!(text, example_text());
        let e = Project::from_json_str(&text).unwrap_err().to_string();
        assert!(e.contains("\"k\" is given twice"), "{e}");
        assert!(serde_json::from_str::<Project>(&text).unwrap_err().to_string().contains("\"k\" is given twice"));
        // The same key in two objects is fine.
        assert!(Project::from_json_str(&example_text()).is_ok());
    }

    /// Issue 24: the streaming reader (repeated keys checked in one pass, the current format read
    /// straight into the project) refuses and accepts what the reader through a tree of values
    /// did, and reads the same project.
    #[test]
    fn the_streaming_reader_reads_what_the_tree_read() {
        let text = example_text();
        let via_tree: Project = serde_json::from_value(serde_json::from_str::<Value>(&text).unwrap()).unwrap();
        assert_eq!(Project::from_json_str(&text).unwrap(), via_tree);
        // A top-level array would deserialise a struct field by field: still not a project.
        let e = Project::from_json_str(&format!("[\"{PROJECT_FORMAT}\", 1]")).unwrap_err().to_string();
        assert!(e.contains("expected a JSON object"), "{e}");
        let e = Project::from_json_str("42").unwrap_err().to_string();
        assert!(e.contains("expected a JSON object"), "{e}");
        // The header's own keys given twice.
        let twice = text.replacen("\"version\": 2,", "\"version\": 2,\n  \"version\": 1,", 1);
        let e = Project::from_json_str(&twice).unwrap_err().to_string();
        assert!(e.contains("\"version\" is given twice"), "{e}");
        // The old, empty `measurements` field goes the migration path and loads; a full one is refused.
        let old = text.replacen("\"version\": 2,", "\"version\": 2,\n  \"measurements\": [],", 1);
        assert_eq!(Project::from_json_str(&old).unwrap(), via_tree);
        let full = text.replacen("\"version\": 2,", "\"version\": 2,\n  \"measurements\": [{\"x\": 1}],", 1);
        let e = Project::from_json_str(&full).unwrap_err().to_string();
        assert!(e.contains("rig readings"), "{e}");
        // An unknown field is still refused, now with its line.
        let unknown = text.replacen("\"version\": 2,", "\"version\": 2,\n  \"colour\": 3,", 1);
        let e = Project::from_json_str(&unknown).unwrap_err().to_string();
        assert!(e.contains("unknown field `colour`") && e.contains("line"), "{e}");
    }

    /// Issue 21 §4: an arm support without L is an error naming L, not L = 0.
    #[test]
    fn a_missing_arm_parameter_is_named() {
        let mut p = crate::io::examples::example("arm-support").unwrap();
        p.arm.as_mut().unwrap().parameters.remove("L");
        let e = Project::from_json_str(&p.to_json_string()).unwrap_err().to_string();
        assert!(e.contains("lack L"), "{e}");
    }

    #[test]
    fn round_trip_and_versions() {
        let l = Linkage::from_pairs(None, &[(1, 3), (2, 3)]).unwrap();
        let mut d = Design::new(l);
        d.set_named("L2", 0.3).unwrap();
        let p = Project::from_design("t", &d, &[Param::K(1)]);
        let back = Project::from_json_str(&p.to_json_string()).unwrap();
        assert_eq!(back, p);
        assert_eq!(back.design().unwrap(), d);
        // Version 1 (no steel springs) loads as version 2.
        let v1 = p.to_json_string().replace("\"version\": 2", "\"version\": 1");
        assert_eq!(Project::from_json_str(&v1).unwrap(), p);
        let newer = p.to_json_string().replace("\"version\": 2", "\"version\": 3");
        let e = Project::from_json_str(&newer).unwrap_err().to_string();
        assert!(e.contains("newer Poise"), "{e}");
        let old_names = p.to_json_string().replace("\"links\"", "\"n_links\"").replace("\"parameters\"", "\"values\"");
        assert_eq!(Project::from_json_str(&old_names).unwrap(), p);
        assert!(Project::from_json_str("{}").unwrap_err().to_string().contains("not a Poise project"));
        assert!(Project::from_json_str("[1").is_err());
    }

    #[test]
    fn parts_follow_a_structural_edit() {
        let mut p = crate::io::examples::example("arm-support").unwrap();
        let old = p.linkage().unwrap();
        assert_eq!(p.subdivisions.iter().map(|s| s.spring).collect::<Vec<_>>(), vec![1, 2]);
        p.spring_bands = vec![SpringBands { spring: 2, material: "m".into(), bands: 3, mount_offset_m: 0.0 }];
        // Spring 1 removed: spring 2's parts become spring 1's; spring 1's go.
        let fewer = Linkage::from_pairs(Some(3), &[(1, 3)]).unwrap();
        let f = p.follow_structure(&old, &fewer, Some(1));
        assert_eq!(f.spring_bands.iter().map(|b| b.spring).collect::<Vec<_>>(), vec![1]);
        assert_eq!(f.subdivisions.iter().map(|s| s.spring).collect::<Vec<_>>(), vec![1]);
        assert_eq!(f.subdivisions[0].plan, p.subdivisions[1].plan);
        // A link added: the workspace gains a full-turn joint at 0; the limbs stay.
        let more = Linkage::from_pairs(Some(4), &[(1, 3), (1, 3)]).unwrap();
        let f = p.follow_structure(&old, &more, None);
        let ws = f.workspace.unwrap();
        assert_eq!(ws.joint_ranges_rad.len(), 3);
        assert_eq!(ws.joint_ranges_rad[2], [-std::f64::consts::PI, std::f64::consts::PI]);
        assert_eq!(ws.reference_pose_rad.len().max(3), 3);
        assert_eq!(f.limbs, p.limbs);
        assert_eq!(f.subdivisions.len(), 2, "springs joining the same links keep their parts");
        // Spring 2 re-pointed (1-3 → 2-3) without a removal: its parts go.
        let repointed = Linkage::from_pairs(Some(3), &[(1, 3), (2, 3)]).unwrap();
        let f = p.follow_structure(&old, &repointed, None);
        assert_eq!(f.subdivisions.iter().map(|s| s.spring).collect::<Vec<_>>(), vec![1]);
        assert!(f.spring_bands.is_empty());
        // The last link removed: the limbs on it go, the workspace shrinks.
        let two = Linkage::from_pairs(Some(2), &[(1, 2)]).unwrap();
        let f = p.follow_structure(&old, &two, None);
        assert!(f.limbs.iter().all(|l| l.link <= 2));
        assert!(f.workspace.unwrap().joint_ranges_rad.len() <= 1);
    }

    #[test]
    fn invalid_contents_are_refused() {
        let base = r#"{"format":"poise-project","version":1,"linkage":{"links":3,"springs":[{"from":1,"to":3}],"parameters":{PARAMS},"unknowns":[UNK]}}"#;
        let mk = |p: &str, u: &str| base.replace("PARAMS", p).replace("UNK", u);
        assert!(Project::from_json_str(&mk(r#""L2":0.3"#, r#""k1""#)).is_ok());
        assert!(Project::from_json_str(&mk(r#""L9":0.3"#, "")).is_err());
        assert!(Project::from_json_str(&mk(r#""zz":0.3"#, "")).is_err());
        assert!(Project::from_json_str(&mk("", r#""k2""#)).is_err());
        assert!(Project::from_json_str(&mk("", r#""k1","k1""#)).is_err());
        assert!(Project::from_json_str(&mk(r#""L2":1e999"#, "")).is_err());
    }

    #[test]
    fn the_unused_measurements_field_is_dropped_when_empty_and_refused_with_entries() {
        let l = Linkage::from_pairs(None, &[(1, 3), (2, 3)]).unwrap();
        let p = Project::from_design("t", &Design::new(l), &[Param::K(1)]);
        let text = p.to_json_string();
        let with = |m: &str| text.replacen("\"version\": 2,", &format!("\"version\": 1, \"measurements\": {m},"), 1);
        assert_eq!(Project::from_json_str(&with("[]")).unwrap(), p);
        let e = Project::from_json_str(&with(r#"[{"phi1": 1}]"#)).unwrap_err().to_string();
        assert!(e.contains("\"measurements\" holds entries") && e.contains("import it as rig readings"), "{e}");
    }
}
