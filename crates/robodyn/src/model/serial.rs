//! A `Model` as bytes and back, for pickling and for sending robots to other processes.
//!
//! Format: the 8-byte magic `RDMODEL2`, the crate version as a length-prefixed string, then the
//! model in postcard (serde) encoding: every field except the derived constants of
//! `model::derived`, which are rebuilt on load from the same fields, so a model read back is
//! bit-for-bit the one written (same FK, dynamics and IK to the last bit).
//!
//! `RDMODEL1` (written before the model held its root link, `Model::root_inertia`) is the same
//! encoding without that last field: postcard writes a struct's fields one after the other with
//! nothing between them, so the old bytes followed by a zero inertia's encoding are the model with
//! a massless root link, every other field read exactly as before.
use crate::error::{Error, Result};
use crate::model::{Inertia, Model};

/// the magic of the current format
const MAGIC: &[u8; 8] = b"RDMODEL2";
/// the magic of the format without `Model::root_inertia`
const MAGIC_V1: &[u8; 8] = b"RDMODEL1";

impl Model {
    /// the model as bytes (see the module docs for the format)
    ///
    /// ```
    /// use robodyn::model::dh::{DhLink, Convention, model_from_dh};
    /// use robodyn::{Model, math::Se3};
    /// let links = [DhLink::revolute(1.0, 0.0, 0.0, 0.0)];
    /// let m = model_from_dh("1R", &links, Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
    /// let back = Model::from_bytes(&m.to_bytes()).unwrap();
    /// assert_eq!(format!("{m:?}"), format!("{back:?}"));
    /// ```
    pub fn to_bytes(&self) -> Vec<u8> {
        let version = env!("CARGO_PKG_VERSION").as_bytes();
        let mut out = Vec::with_capacity(64 + 512 * self.nv());
        out.extend_from_slice(MAGIC);
        out.push(version.len() as u8);
        out.extend_from_slice(version);
        // serialising plain data into a Vec cannot fail
        out.extend(postcard::to_allocvec(self).expect("a Model serialises"));
        out
    }

    /// a model from bytes written by [`Model::to_bytes`] of the same robodyn version (either
    /// format; see the module docs)
    pub fn from_bytes(bytes: &[u8]) -> Result<Model> {
        let bad = |detail: String| Error::Model(format!("cannot read a pickled robot: {detail}"));
        let magic = bytes.get(..MAGIC.len());
        if bytes.len() < MAGIC.len() + 1 || (magic != Some(MAGIC) && magic != Some(MAGIC_V1)) {
            return Err(bad("the data does not start with a robodyn model header".into()));
        }
        let vlen = bytes[MAGIC.len()] as usize;
        let body = MAGIC.len() + 1 + vlen;
        let version = bytes.get(MAGIC.len() + 1..body).ok_or_else(|| bad("truncated header".into()))?;
        if version != env!("CARGO_PKG_VERSION").as_bytes() {
            return Err(bad(format!(
                "written by robodyn {}, this is robodyn {}",
                String::from_utf8_lossy(version),
                env!("CARGO_PKG_VERSION")
            )));
        }
        let mut model: Model = if magic == Some(MAGIC_V1) {
            // the old fields, then a massless root link (serialising plain data cannot fail)
            let mut old = bytes[body..].to_vec();
            old.extend(postcard::to_allocvec(&Inertia::zero()).expect("an Inertia serialises"));
            postcard::from_bytes(&old)
        } else {
            postcard::from_bytes(&bytes[body..])
        }
        .map_err(|e| bad(e.to_string()))?;
        // the derived constants are not written: rebuilt from the same fields, bit for bit
        model.refresh_derived();
        Ok(model)
    }
}

#[cfg(test)]
mod tests {
    use crate::model::dh::{model_from_dh, Convention, DhLink};
    use crate::model::Inertia;
    use crate::math::{Mat3, Se3, Vec3};
    use crate::Model;

    #[test]
    fn round_trip_is_exact_and_bad_bytes_are_refused() {
        let mut l = DhLink::revolute(0.4, 0.3, 0.1, 0.2);
        l.mass = 2.5;
        let m = model_from_dh("r", &[l, DhLink::revolute(0.2, -1.0, 0.0, 0.0)], Convention::Modified, Se3::identity(), Se3::identity()).unwrap();
        let b = m.to_bytes();
        let back = Model::from_bytes(&b).unwrap();
        assert_eq!(format!("{m:?}"), format!("{back:?}"));
        assert!(Model::from_bytes(&b[..b.len() / 2]).is_err());
        assert!(Model::from_bytes(b"not a model").is_err());
        let mut other = b.clone();
        other[9] ^= 1; // a different version string
        assert!(Model::from_bytes(&other).unwrap_err().to_string().contains("written by robodyn"));
    }

    /// the bytes an older robodyn wrote (`RDMODEL1`: no root link field) for a model without a
    /// root link: the current bytes minus the trailing root inertia, under the old magic
    fn v1_bytes(m: &Model) -> Vec<u8> {
        assert_eq!(m.root_inertia, Inertia::zero());
        let mut b = m.to_bytes();
        let tail = postcard::to_allocvec(&Inertia::zero()).unwrap();
        assert!(b.ends_with(&tail));
        b.truncate(b.len() - tail.len());
        b[..8].copy_from_slice(b"RDMODEL1");
        b
    }

    #[test]
    fn root_link_round_trips_and_old_files_still_load() {
        let mut l = DhLink::revolute(0.4, 0.3, 0.1, 0.2);
        l.mass = 2.5;
        let m = model_from_dh("r", &[l, DhLink::revolute(0.2, -1.0, 0.0, 0.0)], Convention::Modified, Se3::identity(), Se3::identity()).unwrap();
        // a file from before the root link: every field as it was, the root link massless
        let old = Model::from_bytes(&v1_bytes(&m)).unwrap();
        assert_eq!(format!("{m:?}"), format!("{old:?}"));
        assert_eq!(old.to_bytes(), m.to_bytes());
        // a root link travels bit for bit
        let root = Inertia { mass: 4.0, com: Vec3::new(0.01, -0.02, 0.03), i_com: Mat3::new(0.1, 1e-3, 0.0, 1e-3, 0.2, 0.0, 0.0, 0.0, 0.3) / 3.0 };
        let r = m.clone().with_root_inertia(root).unwrap();
        let back = Model::from_bytes(&r.to_bytes()).unwrap();
        assert_eq!(back.root_inertia, root);
        assert_eq!(back.to_bytes(), r.to_bytes());
        assert_eq!(format!("{r:?}"), format!("{back:?}"));
        // an old file cut short is still refused
        let v1 = v1_bytes(&m);
        assert!(Model::from_bytes(&v1[..v1.len() - 3]).is_err());
        // a non-physical root link is refused like a body's
        let mut bad = root;
        bad.mass = -1.0;
        assert!(m.clone().with_root_inertia(bad).unwrap_err().to_string().contains("root link body mass must be >= 0"));
        bad = root;
        bad.i_com[(0, 0)] = -1.0;
        assert!(m.with_root_inertia(bad).is_err());
    }
}
