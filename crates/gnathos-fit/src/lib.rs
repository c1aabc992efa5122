//! Scaling, registration and surface comparison of mandibles (paper §4.3 and §5).
//!
//! | module | what |
//! |---|---|
//! | [`transform`] | 4×4 transforms (rigid, similarity, affine, growth) with JSON, applied to points and meshes |
//! | [`correspondence`] | pairing two [`gnathos_mesh::LandmarkSet`]s by id; FRE / TRE |
//! | [`kabsch`], [`umeyama`], [`affine`] | closed-form landmark fits |
//! | [`register`] | a landmark fit with FRE (fiducials) and TRE (the other landmarks) |
//! | [`chin_axis`] | the paper's protocol: chin landmarks 1, 2, 3 in coincidence, then a rotation about the chin axis |
//! | [`loo`] | leave-one-landmark-out TRE of a warp + registration |
//! | [`icp`] | trimmed point-to-plane ICP on surfaces |
//! | [`scaling`] | uniform, growth (the paper's), similarity, affine and TPS scaling |
//! | [`tps`] | 3D thin-plate spline warp, kernel U(r) = r |
//! | [`landmark`] | automatic landmarks: FPFH + RANSAC global alignment, scaled point-to-plane ICP, CPD deformation, several templates combined by geometric median |
//! | [`transfer`] | template landmark transfer: PCA starts + symmetric similarity/affine ICP, closest-point snap |
//! | [`compare`] | signed closest-point distances (angle-weighted pseudo-normals), statistics, Hausdorff |
//!
//! Conventions: millimetres; a transform maps *source* coordinates to *target* coordinates
//! (`target_from_source`); matrices are row-major 4×4 acting on column vectors `[x y z 1]ᵀ`.

pub mod affine;
pub mod chin_axis;
pub mod compare;
pub mod correspondence;
pub mod error;
pub mod icp;
pub mod kabsch;
pub mod landmark;
pub mod loo;
pub mod register;
pub mod scaling;
pub mod tps;
pub mod transfer;
pub mod transform;
pub mod umeyama;

pub use affine::fit_affine;
pub use chin_axis::{
    chin_axis_registration, chin_collinearity_deg, rotation_angle_about_axis, ChinAxisOptions,
    ChinAxisRegistration,
};
pub use compare::{
    compare_meshes, percentile, CompareOptions, Comparison, ComparisonSummary, DirectionDistances,
    DistanceStats, SignedDistanceField, SurfaceFeature,
};
pub use correspondence::{correspondences, landmark_errors, Correspondence, LandmarkErrors};
pub use error::{CorrespondenceError, FitError};
pub use icp::{icp, IcpError, IcpOptions, IcpResult};
pub use kabsch::kabsch;
pub use landmark::{
    place_landmarks, AutoLandmarks, CombinedLandmark, LandmarkError, LandmarkOptions, Template,
    TemplateFit,
};
pub use loo::{leave_one_out, LooPose};
pub use register::{register_landmarks, LandmarkFit, LandmarkRegistration};
pub use scaling::{
    fit_warp, growth_scaling, scale_mesh, uniform_scaling, GrowthFactors, GrowthOptions,
    GrowthReport, Scaled, ScalingError, ScalingMethod, ScalingTarget, ThirdDirection, Warp,
};
pub use tps::{Tps, TpsError};
pub use transfer::{
    transfer_landmarks, Hypothesis, LandmarkTransfer, TransferError, TransferOptions,
    TransferredLandmark,
};
pub use transform::{Transform, TransformError, TransformKind};
pub use umeyama::umeyama;
