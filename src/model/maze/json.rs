//! A maze's JSON text in the bundled mazes' layout: the one writer of maze files (the editor's saves, generated mazes), with numbers as serde writes them (shortest round-trip).

use std::io;

use super::Maze;

/// A maze as pretty JSON in the bundled mazes' layout: each of its keys on a line, each
/// obstacle on a line, everything deeper inline with spaces; ends with a newline.
///
/// # Errors
/// What serde_json says (nothing a maze's plain data can cause).
pub fn to_json(maze: &Maze) -> Result<Vec<u8>, serde_json::Error> {
    let mut out = Vec::new();
    let mut ser = serde_json::Serializer::with_formatter(&mut out, MazeFormatter::default());
    serde::Serialize::serialize(maze, &mut ser)?;
    out.push(b'\n');
    Ok(out)
}

/// A container being written, for [`MazeFormatter`].
struct Level {
    multiline: bool,
    has_value: bool,
}

/// serde_json's formatter for [`to_json`]: the top object and the arrays directly in it are
/// written one item per line, deeper containers inline as `{ "a": 1, "b": [1, 2] }`.
#[derive(Default)]
struct MazeFormatter {
    levels: Vec<Level>,
}

impl MazeFormatter {
    fn open<W: ?Sized + io::Write>(&mut self, w: &mut W, array: bool) -> io::Result<()> {
        let depth = self.levels.len();
        self.levels.push(Level {
            multiline: depth == 0 || (array && depth == 1),
            has_value: false,
        });
        w.write_all(if array { b"[" } else { b"{" })
    }

    fn item<W: ?Sized + io::Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        let depth = self.levels.len();
        let Some(level) = self.levels.last_mut() else {
            return Ok(());
        };
        level.has_value = true;
        if level.multiline {
            w.write_all(if first { b"\n" } else { b",\n" })?;
            w.write_all("  ".repeat(depth).as_bytes())
        } else {
            w.write_all(if first { b"" } else { b", " })
        }
    }

    fn close<W: ?Sized + io::Write>(&mut self, w: &mut W, array: bool) -> io::Result<()> {
        let level = self.levels.pop();
        if let Some(Level {
            multiline,
            has_value: true,
        }) = level
        {
            if multiline {
                w.write_all(b"\n")?;
                w.write_all("  ".repeat(self.levels.len()).as_bytes())?;
            } else if !array {
                w.write_all(b" ")?;
            }
        }
        w.write_all(if array { b"]" } else { b"}" })
    }
}

impl serde_json::ser::Formatter for MazeFormatter {
    fn begin_array<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.open(w, true)
    }
    fn end_array<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.close(w, true)
    }
    fn begin_array_value<W: ?Sized + io::Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> io::Result<()> {
        self.item(w, first)
    }
    fn begin_object<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.open(w, false)
    }
    fn end_object<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.close(w, false)
    }
    fn begin_object_key<W: ?Sized + io::Write>(
        &mut self,
        w: &mut W,
        first: bool,
    ) -> io::Result<()> {
        let inline_first = first && !self.levels.last().is_some_and(|l| l.multiline);
        self.item(w, first)?;
        if inline_first {
            w.write_all(b" ")?;
        }
        Ok(())
    }
    fn begin_object_value<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }
}
