//! The sample format and the training samples read from ALFRED.
//!
//! A sample is `sentence [<SEP> context] <BOS> [GOAL ; ]0.Action(arg[,arg]) 1.Action(...) ... <EOS>`:
//! the request sentence (normalised: trimmed, white space collapsed, lower-cased), the
//! optional grounding context (Graph2NL text), then what the model learns to write: the
//! task's goal in the [goal language](crate::goal) when the samples carry goals, and the
//! plan. [`alfred_samples`] writes them from ALFRED trajectories: the context with the
//! planner's own code on each rebuilt world, the goal from the trajectory's labelled task.

use std::path::{Path, PathBuf};

use crate::alfred::dataset::{trajectory_files, Trajectory};
use crate::alfred::Library;
use crate::goal::Goal;
use crate::pipeline::{ContextMode, ContextSource};
use crate::subgoal::{format_proposal, Subgoal};

use super::tokenizer::{PlanTokenizer, BOS, EOS, SEP};
use super::Error;

/// One training sample: request sentence, context (empty for none), the task's goal (for
/// models that write goals) and the expert plan.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingSample {
    /// The request sentence.
    pub sentence: String,
    /// The grounding context, empty for none.
    pub context: String,
    /// The goal the sentence asks for, written before the plan when present.
    pub task_goal: Option<Goal>,
    /// The expert subgoals.
    pub plan: Vec<Subgoal>,
}

/// A sample as token ids; the model learns `ids[plan_start..]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EncodedSample {
    /// Prompt, goal, plan and `<EOS>` ids.
    pub ids: Vec<u32>,
    /// Index of the first token after `<BOS>` (the goal's, else the plan's).
    pub plan_start: usize,
}

/// Trims, collapses white space and lower-cases a goal sentence, as the models are trained.
pub fn normalize_goal(goal: &str) -> String {
    goal.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .to_lowercase()
}

/// The prompt text: `goal [<SEP> context] <BOS>`.
///
/// ```
/// use roblm::lm::sample::prompt_text;
/// assert_eq!(prompt_text("Cool a mug.", ""), "cool a mug. <BOS>");
/// assert_eq!(prompt_text("cool a mug", "fnk sink"), "cool a mug <SEP> fnk sink <BOS>");
/// ```
pub fn prompt_text(goal: &str, context: &str) -> String {
    let goal = normalize_goal(goal);
    let context = context.trim();
    if context.is_empty() {
        format!("{goal} {BOS}")
    } else {
        format!("{goal} {SEP} {context} {BOS}")
    }
}

/// The prompt's token ids, `goal [<SEP> context] <BOS>`, in at most `max_tokens` ids when
/// given. A longer prompt loses the end of its context (the goal, `<SEP>` and `<BOS>`
/// stay); when even the goal does not fit, the context goes and the goal is cut. Training
/// and [`Gpt2Proposer`](super::Gpt2Proposer) both encode prompts here, so a model sees at
/// planning time the prompts it was trained on. Returns the ids and whether anything was cut.
pub fn encode_prompt(
    tokenizer: &PlanTokenizer,
    goal: &str,
    context: &str,
    max_tokens: Option<usize>,
) -> Result<(Vec<u32>, bool), Error> {
    let mut ids = tokenizer.encode(&prompt_text(goal, context))?;
    let Some(max) = max_tokens else {
        return Ok((ids, false));
    };
    if ids.len() <= max {
        return Ok((ids, false));
    }
    if max < 2 {
        return Err(Error::Invalid(format!(
            "a prompt needs at least 2 positions, {max} allowed"
        )));
    }
    let excess = ids.len() - max;
    let bos = ids.len() - 1;
    match ids.iter().position(|&t| t == tokenizer.sep_id()) {
        // Enough context to drop: cut its end, keep `<BOS>`.
        Some(sep) if bos - (sep + 1) >= excess => {
            ids.drain(bos - excess..bos);
        }
        sep => {
            let goal_end = sep.unwrap_or(bos);
            ids.truncate(goal_end.min(max - 1));
            ids.push(tokenizer.bos_id());
        }
    }
    Ok((ids, true))
}

impl TrainingSample {
    /// What follows `<BOS>`: `GOAL ; PLAN`, or the plan alone.
    pub fn target(&self) -> String {
        format_proposal(self.task_goal.as_ref(), &self.plan)
    }

    /// The full text, `prompt [goal ; ]plan <EOS>`.
    pub fn text(&self) -> String {
        format!(
            "{} {} {EOS}",
            prompt_text(&self.sentence, &self.context),
            self.target()
        )
    }

    /// Token ids, with where the plan starts.
    pub fn encode(&self, tokenizer: &PlanTokenizer) -> Result<EncodedSample, Error> {
        Ok(self.encode_within(tokenizer, None)?.0)
    }

    /// Token ids with the prompt in at most `max_prompt_tokens` (see [`encode_prompt`]);
    /// also whether the prompt was cut.
    pub fn encode_within(
        &self,
        tokenizer: &PlanTokenizer,
        max_prompt_tokens: Option<usize>,
    ) -> Result<(EncodedSample, bool), Error> {
        let (mut ids, cut) =
            encode_prompt(tokenizer, &self.sentence, &self.context, max_prompt_tokens)?;
        let plan_start = ids.len();
        ids.extend(tokenizer.encode(&format!("{} {EOS}", self.target()))?);
        Ok((EncodedSample { ids, plan_start }, cut))
    }
}

/// What a graph-context sample gets when its sentence names no type of the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MissingTarget {
    /// No context (what the planner proposes with then).
    #[default]
    Empty,
    /// The context of the trajectory's `pddl_params.object_target`.
    Oracle,
    /// Leave the sample out.
    Skip,
}

/// How [`alfred_samples`] writes samples.
#[derive(Debug, Clone, Default)]
pub struct SampleOptions {
    /// The context the samples carry.
    pub context: ContextMode,
    /// How their context text is written.
    pub source: ContextSource,
    /// What a graph-context sample whose sentence names no scene type gets.
    pub missing_target: MissingTarget,
    /// Whether each sample's target starts with the trajectory's task goal.
    pub goals: bool,
}

/// What converting a split into samples did.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct ConversionStats {
    /// Trajectories read.
    pub trajectories: usize,
    /// Trajectories whose plan the sample format cannot write (an empty argument, an
    /// unknown action) or that have no label.
    pub unusable_plans: usize,
    /// Trajectories whose file or world failed to load (skipped).
    pub failed: usize,
    /// Samples written.
    pub samples: usize,
    /// Graph-context samples whose sentence named no type of the scene.
    pub no_target: usize,
    /// Of those, left out (`MissingTarget::Skip`).
    pub skipped: usize,
}

/// One trajectory's samples (one per goal sentence).
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectorySamples {
    /// The `traj_data.json` file.
    pub file: PathBuf,
    /// Its samples.
    pub samples: Vec<TrainingSample>,
}

/// The samples of an ALFRED split: one per (trajectory, goal sentence), with the context
/// of `options.context` written on each rebuilt world (`library` is needed for any
/// context but none) and, with `options.goals`, the trajectory's task goal. Unusable
/// trajectories are counted, never fatal; an unreadable split is an error.
pub fn alfred_samples(
    split: &Path,
    mut library: Option<&mut Library>,
    options: &SampleOptions,
) -> Result<(Vec<TrajectorySamples>, ConversionStats), Error> {
    if options.context != ContextMode::None && library.is_none() {
        return Err(Error::Invalid(format!(
            "the {} context rebuilds the ALFRED worlds: give the floor-plan layouts",
            options.context
        )));
    }
    let files = trajectory_files(split, None).map_err(|e| Error::Data {
        path: split.display().to_string(),
        message: e.to_string(),
    })?;
    if files.is_empty() {
        return Err(Error::Data {
            path: split.display().to_string(),
            message: "no <task>/<trial>/traj_data.json below it".into(),
        });
    }
    let mut stats = ConversionStats::default();
    let mut out = Vec::new();
    let started = std::time::Instant::now();
    for (n, file) in files.iter().enumerate() {
        stats.trajectories += 1;
        if n % 500 == 0 {
            log::info!(
                "{}: samples of trajectory {n}/{} ({:.0} s)",
                split.display(),
                files.len(),
                started.elapsed().as_secs_f64()
            );
        }
        let trajectory = match Trajectory::load(file) {
            Ok(t) => t,
            Err(e) => {
                log::warn!("skipped: {e}");
                stats.failed += 1;
                continue;
            }
        };
        let (plan, task) = match (trajectory.expert_subgoals(file), trajectory.dataset_task()) {
            (Ok(p), Some(t)) if !p.is_empty() => (p, t),
            (Err(issue), _) => {
                log::debug!("{issue}");
                stats.unusable_plans += 1;
                continue;
            }
            _ => {
                stats.unusable_plans += 1;
                continue;
            }
        };
        let task_goal = if options.goals {
            match crate::alfred::goal::dataset_goal(&task) {
                Ok(g) => Some(g),
                Err(e) => {
                    log::debug!("{}: {e}", file.display());
                    stats.unusable_plans += 1;
                    continue;
                }
            }
        } else {
            None
        };
        let scene = match (&mut library, options.context) {
            (_, ContextMode::None) | (None, _) => None,
            (Some(lib), _) => match lib.world_of(file, &trajectory) {
                Ok(w) => Some(w.scene()),
                Err(e) => {
                    log::warn!("skipped: {e}");
                    stats.failed += 1;
                    continue;
                }
            },
        };
        let mut samples = Vec::new();
        for sentence in trajectory.goal_sentences() {
            let context = match &scene {
                None => String::new(),
                Some(scene) => match options
                    .source
                    .context(scene, &sentence, options.context, None)
                {
                    Ok(c) => c.text,
                    Err(refusal) => {
                        stats.no_target += 1;
                        log::debug!("{}: {}", file.display(), refusal.reason);
                        match options.missing_target {
                            MissingTarget::Empty => String::new(),
                            MissingTarget::Oracle => options
                                .source
                                .context(
                                    scene,
                                    &sentence,
                                    options.context,
                                    Some(&task.params.object_target),
                                )
                                .map(|c| c.text)
                                .unwrap_or_default(),
                            MissingTarget::Skip => {
                                stats.skipped += 1;
                                continue;
                            }
                        }
                    }
                },
            };
            samples.push(TrainingSample {
                sentence,
                context,
                task_goal: task_goal.clone(),
                plan: plan.clone(),
            });
        }
        stats.samples += samples.len();
        out.push(TrajectorySamples {
            file: file.clone(),
            samples,
        });
    }
    log::info!(
        "{}: {} trajectories read, {} unusable, {} failed, in {:.1} s",
        split.display(),
        stats.trajectories,
        stats.unusable_plans,
        stats.failed,
        started.elapsed().as_secs_f64()
    );
    Ok((out, stats))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_prompts_lose_the_end_of_their_context() {
        let texts = ["cool a mug <SEP> fnk sink dnj mug <BOS> 0.GotoLocation(fridge) <EOS>"; 20];
        let tok = PlanTokenizer::train(texts.iter(), 300, &[]).unwrap();
        let context = "fnk sink dnj mug ".repeat(30);
        let (full, cut) = encode_prompt(&tok, "cool a mug", &context, None).unwrap();
        assert!(!cut);
        let (ids, cut) = encode_prompt(&tok, "cool a mug", &context, Some(20)).unwrap();
        assert!(cut);
        assert_eq!(ids.len(), 20);
        // Goal, <SEP> and the context's beginning kept, <BOS> last.
        assert_eq!(&ids[..19], &full[..19]);
        assert_eq!(ids[19], tok.bos_id());
        // Short prompts are untouched; a goal longer than the limit is cut, its context gone.
        let (short, cut) = encode_prompt(&tok, "cool a mug", "sink", Some(20)).unwrap();
        assert!(!cut && short.len() < 20);
        let long_goal = "cool a mug ".repeat(20);
        let (ids, cut) = encode_prompt(&tok, &long_goal, &context, Some(8)).unwrap();
        assert!(cut);
        assert_eq!(ids.len(), 8);
        assert!(!ids.contains(&tok.sep_id()));
        assert_eq!(ids[7], tok.bos_id());
        assert!(encode_prompt(&tok, &long_goal, "", Some(1)).is_err());
    }

    #[test]
    fn samples_carry_the_task_goal_before_the_plan() {
        let dir = std::env::temp_dir().join(format!("roblm-sample-{}", std::process::id()));
        let trial = dir.join("task/trial_1");
        std::fs::create_dir_all(&trial).unwrap();
        let file = trial.join("traj_data.json");
        std::fs::write(
            &file,
            r#"{"task_type": "pick_and_place_simple",
                "pddl_params": {"object_target": "Apple", "parent_target": "Fridge"},
                "turk_annotations": {"anns": [{"task_desc": "Put  the Apple away. "}]},
                "plan": {"high_pddl": [
                  {"discrete_action": {"action": "GotoLocation", "args": ["fridge"]}, "planner_action": {"action": "GotoLocation"}},
                  {"discrete_action": {"action": "PutObject", "args": ["apple", "fridge"]}, "planner_action": {"action": "PutObject"}},
                  {"discrete_action": {"action": "NoOp", "args": []}, "planner_action": {"action": "End"}}]},
                "scene": {"floor_plan": "FloorPlan3", "scene_num": 3,
                  "init_action": {"x": 0, "z": 0, "rotation": 0, "horizon": 30}, "object_poses": []},
                "images": []}"#,
        )
        .unwrap();
        let plain = alfred_samples(&dir, None, &SampleOptions::default()).unwrap();
        assert_eq!(plain.1.samples, 1);
        assert_eq!(
            plain.0[0].samples[0].text(),
            "put the apple away. <BOS> 0.GotoLocation(fridge) 1.PutObject(apple,fridge) <EOS>"
        );
        let goals = SampleOptions {
            goals: true,
            ..Default::default()
        };
        let (records, _) = alfred_samples(&dir, None, &goals).unwrap();
        assert_eq!(
            records[0].samples[0].text(),
            "put the apple away. <BOS> inReceptacle(apple,fridge) !opened(*receptacle) ; \
             0.GotoLocation(fridge) 1.PutObject(apple,fridge) <EOS>"
        );
        // A graph context needs the worlds.
        let graph = SampleOptions {
            context: ContextMode::Graph,
            ..Default::default()
        };
        assert!(alfred_samples(&dir, None, &graph).is_err());
        // An unlabelled trajectory has no sample.
        std::fs::write(
            &file,
            r#"{"turk_annotations": {"anns": [{"task_desc": "x"}]},
                "scene": {"floor_plan": "FloorPlan3", "scene_num": 3,
                  "init_action": {"x": 0, "z": 0, "rotation": 0, "horizon": 30}, "object_poses": []}}"#,
        )
        .unwrap();
        let (records, stats) = alfred_samples(&dir, None, &SampleOptions::default()).unwrap();
        assert!(records.is_empty());
        assert_eq!(stats.unusable_plans, 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
