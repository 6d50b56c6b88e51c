//! Forward kinematics: the pose of every body and of the tool.
use crate::model::data::Data;
use crate::model::Model;
use crate::math::Se3;

/// poses of all bodies for configuration `q` (n): fills `data.kinematics.li_mi`, `data.kinematics.o_mi`, `data.o_tool`
#[inline]
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    // body poses, base to tip: oMi = oM(parent) * x_tree * motion(q_i)
    for (i, j) in model.joints.iter().enumerate() {
        data.kinematics.li_mi[i] = j.local_pose(q[i]);
        data.kinematics.o_mi[i] = match j.parent {
            Some(p) => j.compose(&data.kinematics.o_mi[p], q[i]),
            None => j.compose(&model.base, q[i]),
        };
    }
    // tool pose: body frame -> link frame -> tool
    let b = model.tool_body;
    data.o_tool = data.kinematics.o_mi[b].mul(&model.tool_in_body);
}

/// the world poses of all bodies, `data.kinematics.o_mi`, and nothing else (no parent-relative
/// poses, no tool): the chain walk (chain.rs) for 6- and 7-joint serial chains whose tool is on
/// the last body, else `forward_kinematics`. For algorithms that need only the world poses (the
/// RNEA derivatives); inlined into their `simd::dispatch!` builds.
#[inline(always)]
pub fn body_poses(model: &Model, data: &mut Data, q: &[f64]) {
    if model.is_chain && model.tool_body + 1 == model.nv() {
        match model.nv() {
            6 => return body_poses_chain::<6>(model, data, q),
            7 => return body_poses_chain::<7>(model, data, q),
            _ => {}
        }
    }
    forward_kinematics(model, data, q);
}

#[inline(always)]
fn body_poses_chain<const N: usize>(model: &Model, data: &mut Data, q: &[f64]) {
    let ch = crate::kinematics::chain::Chain::<N>::new(model);
    let qa: [f64; N] = std::array::from_fn(|i| q[i]);
    let o = &mut data.kinematics.o_mi;
    ch.walk(model, &qa, |i, x| o[i] = x.to_se3());
}

/// tool pose only, for a serial chain or the tool's support (the fast path of `fk`)
#[inline]
pub fn tool_pose(model: &Model, data: &mut Data, q: &[f64]) -> Se3 {
    if model.is_chain {
        // 6 and 7 joints: the fused chain walk (chain.rs) in AVX2 registers where the CPU has them
        let x = match model.nv() {
            6 => tool_pose_chain_cpu::<6>(model, q),
            7 => tool_pose_chain_cpu::<7>(model, q),
            _ => tool_pose_walk(model, q),
        };
        data.o_tool = x;
        x
    } else {
        forward_kinematics(model, data, q);
        data.o_tool
    }
}

/// the tool pose of a serial chain by `Joint::compose`, without storing the bodies
#[inline]
fn tool_pose_walk(model: &Model, q: &[f64]) -> Se3 {
    {
        let mut x = model.base;
        for (i, j) in model.joints.iter().enumerate().take(model.tool_body + 1) {
            x = j.compose(&x, q[i]);
        }
        x.mul(&model.tool_in_body)
    }
}

/// `Chain::walk` of an N-joint chain for the dispatch (lanes and FMA unused: the same operations
/// in wider registers, bit for bit)
#[inline(always)]
fn tool_pose_chain_k<const W: usize, const F: bool, const N: usize>(model: &Model, q: &[f64]) -> Se3 {
    let ch = crate::kinematics::chain::Chain::<N>::new(model);
    let qa: [f64; N] = std::array::from_fn(|i| q[i]);
    ch.walk(model, &qa, |_, _| {}).to_se3()
}

crate::simd::dispatch! {
    /// `tool_pose_chain_k` compiled for AVX2 where the CPU has it (as the Jacobian's chain walk)
    fn tool_pose_chain_cpu<const N: usize>(model: &Model, q: &[f64]) -> Se3 = tool_pose_chain_k::<N>, max = crate::simd::Level::Avx2
}

/// world pose of link frame i (body frame composed with its frame_post); needs `forward_kinematics`
#[inline]
pub fn link_frame(model: &Model, data: &Data, i: usize) -> Se3 {
    data.kinematics.o_mi[i].mul(&model.joints[i].frame_post)
}
