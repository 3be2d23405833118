//! Any input file: a packing of spheres or a list of contacts, whichever its format says. Above
//! both readers, so that neither needs the other.

use std::path::Path;

use crate::contacts::ContactList;
use crate::error::{PackingError, Src};
use crate::formats::{format, read, LoadOptions};
use crate::model::Packing;
use crate::Format;

/// What an input file holds: grains, or a list of contacts between grains.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// A packing of spheres.
    Packing(Packing),
    /// An explicit contact list.
    Contacts(ContactList),
}

impl Input {
    /// Reads and parses a file of any format ([`Input::parse`]).
    ///
    /// # Errors
    ///
    /// As [`Input::parse`], and when the file cannot be read (as UTF-8 text).
    pub fn load(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Input, PackingError> {
        let path = path.as_ref();
        Input::parse(path, &read(path)?, options)
    }

    /// Parses a packing or a contact list, whichever the format (given or detected) says.
    ///
    /// # Errors
    ///
    /// As [`Packing::parse`] and [`ContactList::parse`].
    pub fn parse(path: &Path, text: &str, options: &LoadOptions) -> Result<Input, PackingError> {
        match format(Src { path }, text, options)? {
            Format::ContactList => ContactList::parse(path, text, options).map(Input::Contacts),
            _ => Packing::parse(path, text, options).map(Input::Packing),
        }
    }
}
