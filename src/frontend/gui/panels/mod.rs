//! The workbench's panels, one file each: the settings and run controls, the evolution tab, the replay tab, the maze editor and the evaluate tab. Each lays out from the state it is lent and asks for work by pushing commands.

pub mod editor;
pub mod evaluate;
pub mod evolution;
pub mod replay;
pub mod settings;
