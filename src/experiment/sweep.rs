//! Parameter sweeps: a `[sweep]` table in the experiment TOML gives lists of values for any keys (`"pde.crossover_rate" = [0.5, 0.9]`, `seed = [1, 2, 3]`); the settings are their cartesian product, each an experiment of its own, and the jobs are the settings × the shards.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::config::{ConfigError, ConfigSource, ExperimentConfig, read_config_text};
use super::mazes::resolve_maze;

/// The most settings one sweep may have.
pub const MAX_SETTINGS: usize = 10_000;

/// A sweep job's place, as its results folder records it (merge groups folders by it).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepJob {
    /// The sweep's identity (a hash of its whole TOML).
    pub sweep_id: String,
    /// This setting, 0-based.
    pub setting: usize,
    /// Settings in all.
    pub settings: usize,
    /// The swept keys and this setting's values, in the sweep's key order.
    pub values: Vec<SweptValue>,
}

/// A swept key and one setting's value of it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct SweptValue {
    /// The dotted key (`pde.crossover_rate`).
    pub key: String,
    /// Its value, as TOML text.
    pub value: String,
}

impl<'de> Deserialize<'de> for SweptValue {
    /// Reads `{"key", "value"}`, and the `["key", "value"]` pairs that checkpoints written
    /// before it was named hold.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Named {
            key: String,
            value: String,
        }
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Form {
            Named(Named),
            Pair(String, String),
        }
        Ok(match Form::deserialize(d)? {
            Form::Named(Named { key, value }) | Form::Pair(key, value) => Self { key, value },
        })
    }
}

/// A sweep: the experiment TOML without its `[sweep]` table, and the swept keys with their
/// values (sorted by key).
#[derive(Clone, Debug)]
pub struct Sweep {
    base: toml::Table,
    keys: Vec<(String, Vec<toml::Value>)>,
    path: PathBuf,
    id: String,
}

impl Sweep {
    /// Reads an experiment TOML with or without a `[sweep]` table (without one it is a sweep
    /// of one setting).
    ///
    /// # Errors
    /// A [`ConfigError`] naming the file and the key.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let text = read_config_text(path)?;
        Self::from_toml_str(&text, path)
    }

    /// [`Sweep::load`] on text already read; `path` names it and anchors relative paths.
    ///
    /// # Errors
    /// A [`ConfigError`] naming the file and the key.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, ConfigError> {
        let source = ConfigSource::File(path.to_owned());
        let parse = |message: String| ConfigError::Parse {
            source_of: source.clone(),
            message,
        };
        let mut base: toml::Table = toml::from_str(text)
            .map_err(|e| parse(e.to_string().trim_end().replace('\n', "\n  ")))?;
        let mut keys = Vec::new();
        if let Some(sweep) = base.remove("sweep") {
            let toml::Value::Table(sweep) = sweep else {
                return Err(parse("sweep must be a table of lists".to_owned()));
            };
            for (key, values) in sweep {
                let toml::Value::Array(values) = values else {
                    return Err(parse(format!("sweep.\"{key}\" must be a list of values")));
                };
                if values.is_empty() {
                    return Err(parse(format!("sweep.\"{key}\" lists no value")));
                }
                keys.push((key, values));
            }
        }
        let settings = keys
            .iter()
            .try_fold(1usize, |n, (_, v)| n.checked_mul(v.len()))
            .filter(|&n| n <= MAX_SETTINGS);
        if settings.is_none() {
            return Err(ConfigError::Invalid {
                source_of: source,
                problems: vec![format!(
                    "the sweep has more than {MAX_SETTINGS} settings (the product of its lists' lengths)"
                )],
            });
        }
        let sweep = Self {
            base,
            keys,
            path: path.to_owned(),
            id: format!("{:016x}", fnv1a64(text.as_bytes())),
        };
        // Every setting must make a valid configuration with mazes that load: a bad key,
        // value or maze is refused now, not in the middle of a cluster job. Each maze
        // reference is loaded once, however many settings name it.
        let mut mazes_checked = std::collections::BTreeSet::new();
        for k in 0..sweep.settings() {
            let config = sweep.config(k)?;
            let mut problems = config.problems();
            if problems.is_empty() {
                let references = config.evolution.mazes.iter().chain(
                    config
                        .robustness
                        .mazes
                        .iter()
                        .filter(|_| config.robustness.enabled),
                );
                for reference in references {
                    if mazes_checked.insert(reference.clone())
                        && let Err(e) = resolve_maze(reference, source.base_dir(), None)
                    {
                        problems.push(e.to_string());
                    }
                }
            }
            if !problems.is_empty() {
                return Err(ConfigError::Invalid {
                    source_of: ConfigSource::File(path.to_owned()),
                    problems: problems
                        .into_iter()
                        .map(|p| {
                            if sweep.is_sweep() {
                                format!("sweep setting {k}: {p}")
                            } else {
                                p
                            }
                        })
                        .collect(),
                });
            }
        }
        Ok(sweep)
    }

    /// The number of settings (1 without a `[sweep]` table).
    pub fn settings(&self) -> usize {
        self.keys.iter().map(|(_, v)| v.len()).product()
    }

    /// Whether it sweeps anything.
    pub fn is_sweep(&self) -> bool {
        !self.keys.is_empty()
    }

    /// The swept keys, in order.
    pub fn keys(&self) -> Vec<&str> {
        self.keys.iter().map(|(k, _)| k.as_str()).collect()
    }

    /// Setting `k`'s value of each swept key (the last key varies fastest).
    pub fn values(&self, setting: usize) -> Vec<(String, toml::Value)> {
        let mut rest = setting;
        let mut out: Vec<(String, toml::Value)> = self
            .keys
            .iter()
            .rev()
            .map(|(key, values)| {
                let v = values[rest % values.len()].clone();
                rest /= values.len();
                (key.clone(), v)
            })
            .collect();
        out.reverse();
        out
    }

    /// Setting `k`'s job description.
    pub fn job(&self, setting: usize) -> SweepJob {
        SweepJob {
            sweep_id: self.id.clone(),
            setting,
            settings: self.settings(),
            values: self
                .values(setting)
                .into_iter()
                .map(|(key, v)| SweptValue {
                    key,
                    value: v.to_string(),
                })
                .collect(),
        }
    }

    /// Setting `k`'s configuration: the base with each swept key set.
    ///
    /// # Errors
    /// A key that names no setting, a value of the wrong type or out of range.
    pub fn config(&self, setting: usize) -> Result<ExperimentConfig, ConfigError> {
        let source = ConfigSource::File(self.path.clone());
        let mut table = self.base.clone();
        for (key, value) in self.values(setting) {
            set_dotted(&mut table, &key, value).map_err(|message| ConfigError::Parse {
                source_of: source.clone(),
                message,
            })?;
        }
        let config: ExperimentConfig =
            toml::Value::Table(table)
                .try_into()
                .map_err(|e: toml::de::Error| ConfigError::Parse {
                    source_of: source.clone(),
                    message: format!(
                        "{}{}",
                        if self.is_sweep() {
                            format!("sweep setting {setting}: ")
                        } else {
                            String::new()
                        },
                        e.to_string().trim_end()
                    ),
                })?;
        Ok(config)
    }

    /// The file it was read from.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// Sets `a.b.c` in a TOML table, making the tables on the way.
fn set_dotted(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let (last, path) = parts
        .split_last()
        .ok_or_else(|| format!("sweep key '{key}' is empty"))?;
    let mut here = table;
    for p in path {
        let entry = here
            .entry((*p).to_owned())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        here = entry
            .as_table_mut()
            .ok_or_else(|| format!("sweep key '{key}': '{p}' is not a table"))?;
    }
    here.insert((*last).to_owned(), value);
    Ok(())
}

/// The 64-bit FNV-1a hash.
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_are_the_cartesian_product_with_the_last_key_fastest() {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/tiny.toml"))
                .expect("tiny")
                + "\n[sweep]\n\"pde.crossover_rate\" = [0.5, 0.9]\nseed = [1, 2, 3]\n";
        let path = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/tiny.toml"));
        let sweep = Sweep::from_toml_str(&text, path).expect("sweep");
        assert_eq!(sweep.settings(), 6);
        assert_eq!(sweep.keys(), vec!["pde.crossover_rate", "seed"]);
        let c = sweep.config(4).expect("setting 4");
        assert_eq!((c.pde.crossover_rate, c.seed), (0.9, 2));
        assert_eq!(
            sweep.job(4).values[1],
            SweptValue {
                key: "seed".to_owned(),
                value: "2".to_owned()
            }
        );
        let bad = text.replace("seed = [1, 2, 3]", "\"pde.crossover_rat\" = [0.1]");
        assert!(
            Sweep::from_toml_str(&bad, path)
                .expect_err("unknown key")
                .to_string()
                .contains("crossover_rat")
        );
        let out_of_range = text.replace("[0.5, 0.9]", "[0.5, 1.5]");
        let err = Sweep::from_toml_str(&out_of_range, path)
            .expect_err("out of range")
            .to_string();
        assert!(
            err.contains("sweep setting 3") && err.contains("pde.crossover_rate"),
            "{err}"
        );
    }
}
