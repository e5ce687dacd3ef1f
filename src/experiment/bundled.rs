//! The mazes and experiments shipped with the workbench, compiled in so that they work from any directory.

use super::paper::ENVIRONMENTS;

/// A maze shipped with the workbench.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BundledMaze {
    /// Its name, as configs and the command line give it (`mazes/<stem>.json` in the
    /// repository).
    pub stem: &'static str,
    /// Its file's JSON.
    pub json: &'static str,
}

/// The paper's environment `k` ([`ENVIRONMENTS`]) with its file, `mazes/<stem>.json` (the
/// file's name is the stem: a test checks it).
macro_rules! paper_maze {
    ($k:expr, $file:literal) => {
        BundledMaze {
            stem: ENVIRONMENTS[$k].stem,
            json: include_str!(concat!("../../mazes/", $file)),
        }
    };
}

/// Every bundled maze: the paper's five environments in its order.
pub const MAZES: [BundledMaze; 5] = [
    paper_maze!(0, "arena.json"),
    paper_maze!(1, "o-maze.json"),
    paper_maze!(2, "t-maze.json"),
    paper_maze!(3, "8-maze.json"),
    paper_maze!(4, "s-maze.json"),
];

/// The paper's experiment (its Table 1), the default configuration.
pub const PAPER_TOML: &str = include_str!("../../assets/experiments/paper.toml");

/// The configuration of controllers that generalise (issue 14): the settings the GUI switches
/// on beyond the paper come from it.
pub const GENERALISE_TOML: &str = include_str!("../../assets/experiments/generalise.toml");

/// The JSON of a bundled maze, by stem.
pub fn maze_json(stem: &str) -> Option<&'static str> {
    MAZES.iter().find(|m| m.stem == stem).map(|m| m.json)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_bundled_maze_is_the_file_of_its_stem() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        for m in MAZES {
            let on_disk = std::fs::read_to_string(root.join(format!("mazes/{}.json", m.stem)))
                .expect("the bundled maze's file");
            assert_eq!(on_disk, m.json, "{}", m.stem);
        }
    }
}
