//! Components: where they sit in the chain and what kind they are.

use std::any::{Any, TypeId};
use std::fmt;
use std::sync::Arc;

use crate::model::SourceId;

/// A component statement `KIND NAME key=value…`, values in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    pub name: String,
    pub source: SourceId,
    /// Index of the node this component sits on (a `mass`) or starts at (its top).
    pub node: usize,
    pub kind: ComponentKind,
}

/// What a component is: the checked data of its kind, opaque here.
///
/// The IR does not list the kinds. Each kind's module (in the solver's kind
/// table) defines its own data type and lowers checked parameters into it; the
/// data's type is the kind's identity, so the table finds the kind of a
/// component from [`ComponentKind::data_type`] and hands each module only its
/// own typed data. Adding a kind therefore changes nothing here. Cloning is
/// cheap (the data is shared), which is what sweeps and design variants do.
#[derive(Clone)]
pub struct ComponentKind(Arc<dyn KindData>);

/// The data of a component kind: any plain value that can be compared,
/// printed and shared between threads.
pub trait KindData: Any + fmt::Debug + Send + Sync {
    /// The value as [`Any`], for the kind table's downcast.
    fn as_any(&self) -> &dyn Any;
    /// Whether `other` is the same kind with equal data.
    fn same_as(&self, other: &dyn KindData) -> bool;
}

impl<T: Any + fmt::Debug + Send + Sync + PartialEq> KindData for T {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn same_as(&self, other: &dyn KindData) -> bool {
        other.as_any().downcast_ref::<T>().is_some_and(|o| o == self)
    }
}

impl ComponentKind {
    /// A component of the kind whose data type is `T`.
    pub fn new<T: KindData>(data: T) -> ComponentKind {
        ComponentKind(Arc::new(data))
    }

    /// The kind's data.
    pub fn data(&self) -> &dyn KindData {
        &*self.0
    }

    /// The type of the data: the kind's identity.
    pub fn data_type(&self) -> TypeId {
        self.0.as_any().type_id()
    }

    /// The data, if the kind's data type is `T`.
    pub fn get<T: Any>(&self) -> Option<&T> {
        self.0.as_any().downcast_ref::<T>()
    }

    /// Whether the kind's data type is `T`.
    pub fn is<T: Any>(&self) -> bool {
        self.get::<T>().is_some()
    }

    /// Replaces the data by `f` of a copy of it, when its type is `T`
    /// (returns whether it was).
    pub fn update<T: KindData + Clone>(&mut self, f: impl FnOnce(&mut T)) -> bool {
        let Some(d) = self.get::<T>() else { return false };
        let mut d = d.clone();
        f(&mut d);
        self.0 = Arc::new(d);
        true
    }
}

impl fmt::Debug for ComponentKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

impl PartialEq for ComponentKind {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0) || self.0.same_as(&*other.0)
    }
}
/// A 2×2 complex dynamic stiffness as (re, im) pairs: K11, K12, K21, K22.
pub type RawStiffness = [[f64; 2]; 4];

/// What a plugin kind computes; implemented by the plugin host.
pub trait ExternalStiffness: Send + Sync + fmt::Debug {
    /// The plugin's name, for error messages.
    fn plugin_name(&self) -> &str;
    /// The kind's name, for error messages.
    fn kind_name(&self) -> &str;
    /// Fill the 2×2 dynamic stiffness for parameter values in SI (schema order),
    /// angular frequency ω, area and depth at the component (NaN above a
    /// `spread`). An `Err` carries the plugin's message.
    fn stiffness(&self, values: &[f64], omega: f64, area: f64, depth: f64) -> Result<RawStiffness, String>;
}

/// A component of a plugin kind, with its parameter values in SI in the order of
/// the kind's schema.
#[derive(Debug, Clone)]
pub struct External {
    pub kind: Arc<dyn ExternalStiffness>,
    pub values: Vec<f64>,
    pub thickness: Option<f64>,
}

impl PartialEq for External {
    fn eq(&self, other: &Self) -> bool {
        self.kind.plugin_name() == other.kind.plugin_name()
            && self.kind.kind_name() == other.kind.kind_name()
            && self.values == other.values
            && self.thickness == other.thickness
    }
}
