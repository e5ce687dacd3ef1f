//! The mazes and experiments shipped with the workbench — the paper's five environments, Kheperax's six mazes, the paper's, the generalising and Kheperax's MAP-Elites experiments — compiled in so that they work from any directory.

use super::paper::ENVIRONMENTS;

/// A maze shipped with the workbench.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BundledMaze {
    /// Its name, as configs and the command line give it.
    pub stem: &'static str,
    /// Its file in the repository, relative to `mazes/`.
    pub file: &'static str,
    /// Its file's JSON.
    pub json: &'static str,
}

/// The paper's environment `k` ([`ENVIRONMENTS`]) with its file, `mazes/<stem>.json` (the
/// file's name is the stem: a test checks it).
macro_rules! paper_maze {
    ($k:expr, $file:literal) => {
        bundled_maze!(ENVIRONMENTS[$k].stem, $file)
    };
}

/// A maze named `stem` whose file is `mazes/<file>`.
macro_rules! bundled_maze {
    ($stem:expr, $file:literal) => {
        BundledMaze {
            stem: $stem,
            file: $file,
            json: include_str!(concat!("../../mazes/", $file)),
        }
    };
}

/// The paper's five environments in its order.
pub const PAPER_MAZES: [BundledMaze; 5] = [
    paper_maze!(0, "arena.json"),
    paper_maze!(1, "o-maze.json"),
    paper_maze!(2, "t-maze.json"),
    paper_maze!(3, "8-maze.json"),
    paper_maze!(4, "s-maze.json"),
];

/// Kheperax's six mazes (`scripts/kheperax/make_mazes.py` writes them from the walls
/// Kheperax builds): its three, then their quad variants.
pub const KHEPERAX_MAZES: [BundledMaze; 6] = [
    bundled_maze!("kheperax-standard", "kheperax/standard.json"),
    bundled_maze!("kheperax-pointmaze", "kheperax/pointmaze.json"),
    bundled_maze!("kheperax-snake", "kheperax/snake.json"),
    bundled_maze!("kheperax-quad-standard", "kheperax/quad-standard.json"),
    bundled_maze!("kheperax-quad-pointmaze", "kheperax/quad-pointmaze.json"),
    bundled_maze!("kheperax-quad-snake", "kheperax/quad-snake.json"),
];

/// Every bundled maze: the paper's, then Kheperax's.
pub fn mazes() -> impl Iterator<Item = &'static BundledMaze> {
    PAPER_MAZES.iter().chain(&KHEPERAX_MAZES)
}

/// The paper's experiment (its Table 1), the default configuration.
pub const PAPER_TOML: &str = include_str!("../../assets/experiments/paper.toml");

/// The configuration of controllers that generalise with PDE and novelty (issue 14; it was
/// `generalise.toml` until issue 28): the settings the GUI switches on beyond the paper come from
/// it.
pub const GENERALISE_PDE_TOML: &str = include_str!("../../assets/experiments/generalise-pde.toml");

/// Kheperax's MAP-Elites example, setting for setting (issue 26): the GUI takes Kheperax's
/// task, policy, mazes and episode from it when the task is switched to Kheperax's.
pub const KHEPERAX_ME_TOML: &str = include_str!("../../assets/experiments/kheperax-me.toml");

/// A bundled maze, by stem.
pub fn maze(stem: &str) -> Option<&'static BundledMaze> {
    mazes().find(|m| m.stem == stem)
}

/// The JSON of a bundled maze, by stem.
pub fn maze_json(stem: &str) -> Option<&'static str> {
    maze(stem).map(|m| m.json)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_bundled_maze_is_its_file_and_named_by_it() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        for m in mazes() {
            let on_disk = std::fs::read_to_string(root.join("mazes").join(m.file))
                .expect("the bundled maze's file");
            assert_eq!(on_disk, m.json, "{}", m.stem);
            let name =
                crate::model::maze::Maze::from_json_str(m.json, std::path::Path::new(m.file))
                    .expect("a valid maze")
                    .name;
            assert!(
                m.stem == name || PAPER_MAZES.iter().any(|p| p.stem == m.stem),
                "{}: the maze calls itself {name}",
                m.stem
            );
        }
        for p in PAPER_MAZES {
            assert_eq!(
                p.file,
                format!("{}.json", p.stem),
                "the paper's files are named by stem"
            );
        }
    }
}
