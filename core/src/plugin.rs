//! How a model is named in a scene file: the [`KernelPlugin`] trait that turns a kernel
//! chosen at run time into a monomorphised interaction pass, and the registration macros
//! [`kernel_plugin!`](crate::kernel_plugin) and [`wall_plugin!`](crate::wall_plugin) that
//! make a kernel or a wall model of any crate (Ressac's own or a user's) one file and one
//! line.
//!
//! Integrators, equations of state, motions, gauges and pair passes need no macro: their
//! trait is the plugin trait, registered with `#[typetag::serde(name = "...")]` on the impl.
//! The macros expand to `#[typetag::serde]`, so the calling crate depends on `typetag`.

use crate::force::{ForceModel, ForceSpec};
use crate::kernel::DynKernel;
use glam::{DVec2, DVec3};

/// A kernel named in a scene file (`[kernel] type = "WendlandC2"`).
///
/// The two `force_model_*` methods turn the run-time choice into a monomorphised pair loop;
/// an implementation is always `spec.build(*self)`, which [`kernel_plugin!`](crate::kernel_plugin)
/// writes for a [`Kernel`](crate::kernel::Kernel) type.
#[typetag::serde(tag = "type")]
pub trait KernelPlugin: DynKernel {
    /// The 2D interaction pass with this kernel.
    fn force_model_2d(&self, spec: &ForceSpec) -> Box<dyn ForceModel<DVec2>>;
    /// The 3D interaction pass with this kernel.
    fn force_model_3d(&self, spec: &ForceSpec) -> Box<dyn ForceModel<DVec3>>;
}

/// Registers a [`Kernel`](crate::kernel::Kernel) type (which must be `Serialize +
/// Deserialize`) under a scene name, in 2D and 3D: `kernel_plugin!(MyKernel, "MyKernel");`.
#[macro_export]
macro_rules! kernel_plugin {
    ($type:ty, $name:literal) => {
        #[typetag::serde(name = $name)]
        impl $crate::plugin::KernelPlugin for $type {
            fn force_model_2d(
                &self,
                spec: &$crate::force::ForceSpec,
            ) -> Box<dyn $crate::force::ForceModel<$crate::DVec2>> {
                spec.build(*self)
            }
            fn force_model_3d(
                &self,
                spec: &$crate::force::ForceSpec,
            ) -> Box<dyn $crate::force::ForceModel<$crate::DVec3>> {
                spec.build(*self)
            }
        }
    };
}

/// Registers a wall model under a scene name, in 2D and 3D: `wall_plugin!(MyWall, "MyWall");`.
/// The type must be `Clone + Serialize + Deserialize` and a
/// [`WallModel<V>`](crate::wall::WallModel) for every dimension; its
/// [`WallModel::validate`](crate::wall::WallModel::validate) runs when the scene is built.
#[macro_export]
macro_rules! wall_plugin {
    ($type:ty, $name:literal) => {
        #[typetag::serde(name = $name)]
        impl $crate::wall::WallPlugin for $type {
            fn build_2d(
                &self,
            ) -> Result<Box<dyn $crate::wall::WallModel<$crate::DVec2>>, $crate::SceneError> {
                <Self as $crate::wall::WallModel<$crate::DVec2>>::validate(self)?;
                Ok(Box::new(self.clone()))
            }
            fn build_3d(
                &self,
            ) -> Result<Box<dyn $crate::wall::WallModel<$crate::DVec3>>, $crate::SceneError> {
                <Self as $crate::wall::WallModel<$crate::DVec3>>::validate(self)?;
                Ok(Box::new(self.clone()))
            }
        }
    };
}
