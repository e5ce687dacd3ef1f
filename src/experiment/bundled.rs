//! The mazes and experiments shipped with the workbench, compiled in so that they work from any directory.

/// `(stem, JSON)` of every bundled maze, in the paper's order.
pub const MAZES: [(&str, &str); 5] = [
    ("arena", include_str!("../../mazes/arena.json")),
    ("o-maze", include_str!("../../mazes/o-maze.json")),
    ("t-maze", include_str!("../../mazes/t-maze.json")),
    ("8-maze", include_str!("../../mazes/8-maze.json")),
    ("s-maze", include_str!("../../mazes/s-maze.json")),
];

/// The paper's experiment (its Table 1), the default configuration.
pub const PAPER_TOML: &str = include_str!("../../assets/experiments/paper.toml");

/// The configuration of controllers that generalise (issue 14): the settings the GUI switches
/// on beyond the paper come from it.
pub const GENERALISE_TOML: &str = include_str!("../../assets/experiments/generalise.toml");

/// The JSON of a bundled maze, by stem.
pub fn maze_json(stem: &str) -> Option<&'static str> {
    MAZES.iter().find(|(s, _)| *s == stem).map(|(_, j)| *j)
}
