//! Slurm job arrays: the sbatch scripts that run a sweep's shards as one array job and merge them once every shard has finished.
//!
//! A job is laid out under its output folder `DIR`:
//! - `DIR/slurm/array.sbatch`: array tasks 1 to N, task I running shard I/N with
//!   `--resume` into `DIR/slurm/shard-I-of-N`, so a resubmitted task continues its shard;
//! - `DIR/slurm/merge.sbatch`: `cooplearn merge` of the N shard folders into `DIR`,
//!   submitted to start only after the whole array succeeded (`afterok`);
//! - `DIR/slurm/submit.sh`: both submissions, for a user who did not pass `--submit`;
//! - `DIR/slurm/logs/`: each task's output, `shard-I.log`, and `merge.log`.
//!
//! Every path in the scripts is absolute, and the program is this very binary, so a job
//! runs what the user ran, from wherever Slurm starts it.

use std::io;
use std::path::{Path, PathBuf};
use std::process::Command;

use thiserror::Error;

/// The subfolder of a job's output folder that holds its scripts, shards and logs.
pub const SLURM_DIR: &str = "slurm";
pub const ARRAY_SCRIPT: &str = "array.sbatch";
pub const MERGE_SCRIPT: &str = "merge.sbatch";
pub const SUBMIT_SCRIPT: &str = "submit.sh";

/// Why a job could not be written or submitted.
#[derive(Debug, Error)]
pub enum SlurmError {
    /// A flag whose value Slurm could not take.
    #[error("--{flag}: {message}")]
    Flag { flag: &'static str, message: String },
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: io::Error },
    /// `sbatch` could not be run, or refused the job.
    #[error("sbatch {}: {message}", script.display())]
    Sbatch { script: PathBuf, message: String },
}

/// One sweep (or `reproduce`) as a Slurm array job and its merge job.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SlurmJob {
    /// Names the jobs in the queue: `cooplearn-NAME` and `cooplearn-NAME-merge`.
    pub name: String,
    /// The absolute path of the `cooplearn` binary the tasks run.
    pub program: PathBuf,
    /// The subcommand and its flags, every path in them absolute, without the flags each
    /// task sets itself (`--out`, `--shard`, `--threads`, `--resume`, `--force`).
    pub command: Vec<String>,
    /// Flags of `cooplearn merge` beyond the folders (such as `--include-censored`).
    pub merge_flags: Vec<String>,
    /// Array tasks, one shard each.
    pub tasks: u32,
    /// The absolute output folder: the merged result goes here.
    pub out: PathBuf,
    pub partition: Option<String>,
    /// Slurm's time limit per task, such as `2:00:00` or `1-00:00:00`.
    pub time: Option<String>,
    pub cpus_per_task: u32,
}

/// The files a job was written as.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Scripts {
    pub array: PathBuf,
    pub merge: PathBuf,
    pub submit: PathBuf,
}

/// The ids Slurm gave a submitted job.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Submitted {
    pub array: String,
    pub merge: String,
}

/// Quotes a word for bash: inside single quotes every character is literal but `'`.
fn quote(word: &str) -> String {
    format!("'{}'", word.replace('\'', r"'\''"))
}

/// The words of a command line, quoted, one `\`-continued line each after the first.
fn command_line(words: &[String]) -> String {
    let quoted: Vec<String> = words.iter().map(|w| quote(w)).collect();
    quoted.join(" \\\n    ")
}

impl SlurmJob {
    /// Checks what Slurm cannot take before anything is written: `#SBATCH` lines end at
    /// white space, and `%` starts one of Slurm's file name patterns.
    pub fn check(&self) -> Result<(), SlurmError> {
        let flag = |flag, message: String| Err(SlurmError::Flag { flag, message });
        if self.tasks == 0 {
            return flag("tasks", "must be at least 1".to_string());
        }
        if self.cpus_per_task == 0 {
            return flag("cpus-per-task", "must be at least 1".to_string());
        }
        if !self.out.is_absolute() || !self.program.is_absolute() {
            return flag("out", "the job's paths must be absolute".to_string());
        }
        let out = self.out.display().to_string();
        if out.chars().any(|c| c.is_whitespace() || c == '%') {
            return flag(
                "out",
                format!(
                    "'{out}' holds white space or '%', which an #SBATCH --output line cannot; \
                     choose another folder"
                ),
            );
        }
        let word = |v: &str| {
            !v.is_empty() && !v.chars().any(|c| c.is_whitespace() || "'\"\\#".contains(c))
        };
        if let Some(p) = self.partition.as_deref().filter(|p| !word(p)) {
            return flag("partition", format!("'{p}' is not a partition name"));
        }
        if let Some(t) = self.time.as_deref() {
            let time_chars = t
                .chars()
                .all(|c| c.is_ascii_digit() || c == ':' || c == '-');
            if t.is_empty() || !time_chars || t.starts_with(['-', ':']) {
                return flag(
                    "time",
                    format!(
                        "'{t}' is not a Slurm time limit: minutes, MM:SS, HH:MM:SS, D-HH, \
                         D-HH:MM or D-HH:MM:SS"
                    ),
                );
            }
        }
        Ok(())
    }

    /// The folder of the job's scripts, shards and logs.
    pub fn slurm_dir(&self) -> PathBuf {
        self.out.join(SLURM_DIR)
    }

    /// The folder shard `index` (1-based) of the job writes.
    pub fn shard_dir(&self, index: u32) -> PathBuf {
        self.slurm_dir()
            .join(format!("shard-{index}-of-{}", self.tasks))
    }

    fn logs(&self) -> PathBuf {
        self.slurm_dir().join("logs")
    }

    /// The `#SBATCH` lines both jobs share.
    fn directives(&self, name: &str, cpus: u32, log: &str) -> String {
        let mut s = format!("#SBATCH --job-name={name}\n#SBATCH --cpus-per-task={cpus}\n");
        if let Some(p) = &self.partition {
            s.push_str(&format!("#SBATCH --partition={p}\n"));
        }
        if let Some(t) = &self.time {
            s.push_str(&format!("#SBATCH --time={t}\n"));
        }
        s.push_str(&format!(
            "#SBATCH --output={}\n",
            self.logs().join(log).display()
        ));
        s
    }

    /// The array job: task I runs shard I/N on the task's CPUs, resuming the shard's
    /// folder so that a task that failed or ran out of time continues when resubmitted.
    pub fn array_script(&self) -> String {
        let n = self.tasks;
        let comment = format!(
            "# cooplearn {name}: {n} array tasks, task I running shard I/{n} (written by\n\
             # `cooplearn slurm`). Resubmit the array, or one task I with\n",
            name = self.name
        );
        let setup = format!(
            "out={dir}\"/shard-$shard-of-{n}\"\n\
             # --resume refuses a folder that does not exist, so the task makes its own:\n\
             # a first run starts it, a resubmitted task continues it.\n\
             mkdir -p \"$out\"\n",
            dir = quote(&self.slurm_dir().display().to_string()),
        );
        self.array_job(&comment, "shard-%a.log", &setup, "\"$out\"")
    }

    /// An array job of the command: task I runs it with `--shard I/N`, `--resume` and
    /// `--out OUT` after `setup`; `comment` heads the script.
    fn array_job(&self, comment: &str, log: &str, setup: &str, out: &str) -> String {
        let n = self.tasks;
        let mut words = vec![self.program.display().to_string()];
        words.extend(self.command.iter().cloned());
        format!(
            "#!/bin/bash\n\
             {comment}\
             #   sbatch --array=I {script}\n\
             # to resume what did not finish.\n\
             #SBATCH --array=1-{n}\n\
             {directives}\
             set -euo pipefail\n\
             shard=\"$SLURM_ARRAY_TASK_ID\"\n\
             {setup}\
             exec {command} \\\n    \
             --shard \"$shard/{n}\" --threads \"${{SLURM_CPUS_PER_TASK:-1}}\" --resume \\\n    \
             --out {out}\n",
            script = self.slurm_dir().join(ARRAY_SCRIPT).display(),
            directives =
                self.directives(&format!("cooplearn-{}", self.name), self.cpus_per_task, log),
            command = command_line(&words),
        )
    }

    /// The merge job: every shard folder merged into the output folder. `--force`, so a
    /// job resubmitted after it once finished merges again to the same bytes.
    pub fn merge_script(&self) -> String {
        let comment = format!(
            "# cooplearn {name}: merges the {n} shards of {array} into {out}.\n\
             # Submitted with --dependency=afterok on the array job; cancelled if a task fails.\n",
            name = self.name,
            n = self.tasks,
            array = ARRAY_SCRIPT,
            out = self.out.display(),
        );
        let shards = (1..=self.tasks).map(|i| self.shard_dir(i)).collect();
        self.merge_job(&comment, "merge", &self.out, shards)
    }

    /// A job merging `shards` into `out` (`cooplearn merge --force`), named
    /// `cooplearn-NAME-<job>` and logging to `<job>.log`; `comment` heads the script.
    fn merge_job(&self, comment: &str, job: &str, out: &Path, shards: Vec<PathBuf>) -> String {
        let mut words = vec![
            self.program.display().to_string(),
            "merge".to_string(),
            "--force".to_string(),
        ];
        words.extend(self.merge_flags.iter().cloned());
        words.push("--out".to_string());
        words.push(out.display().to_string());
        words.extend(shards.iter().map(|p| p.display().to_string()));
        format!(
            "#!/bin/bash\n\
             {comment}\
             #SBATCH --kill-on-invalid-dep=yes\n\
             {directives}\
             set -euo pipefail\n\
             exec {command}\n",
            directives = self.directives(
                &format!("cooplearn-{}-{job}", self.name),
                1,
                &format!("{job}.log")
            ),
            command = command_line(&words),
        )
    }

    /// Both submissions by hand, the merge job held until the array succeeds.
    pub fn submit_script(&self) -> String {
        let dir = self.slurm_dir();
        format!(
            "#!/bin/bash\n\
             # Submits the array job of cooplearn {name}, then its merge job after it.\n\
             set -euo pipefail\n\
             array=$(sbatch --parsable {array})\n\
             array=\"${{array%%;*}}\"\n\
             merge=$(sbatch --parsable --dependency=afterok:\"$array\" {merge})\n\
             echo \"array job $array ({n} tasks), merge job ${{merge%%;*}}\"\n",
            name = self.name,
            n = self.tasks,
            array = quote(&dir.join(ARRAY_SCRIPT).display().to_string()),
            merge = quote(&dir.join(MERGE_SCRIPT).display().to_string()),
        )
    }

    /// Writes the three scripts (and makes the logs folder Slurm writes into).
    pub fn write(&self) -> Result<Scripts, SlurmError> {
        self.check()?;
        let logs = self.logs();
        std::fs::create_dir_all(&logs).map_err(|source| SlurmError::Io {
            path: logs.clone(),
            source,
        })?;
        let dir = self.slurm_dir();
        let scripts = Scripts {
            array: dir.join(ARRAY_SCRIPT),
            merge: dir.join(MERGE_SCRIPT),
            submit: dir.join(SUBMIT_SCRIPT),
        };
        let files = [
            (scripts.array.clone(), self.array_script().into_bytes()),
            (scripts.merge.clone(), self.merge_script().into_bytes()),
            (scripts.submit.clone(), self.submit_script().into_bytes()),
        ];
        crate::files::write_all_atomically(&files)
            .map_err(|(path, source)| SlurmError::Io { path, source })?;
        Ok(scripts)
    }
}

/// Runs `sbatch --parsable ARGS SCRIPT` and returns the job id it printed.
fn sbatch(args: &[String], script: &Path) -> Result<String, SlurmError> {
    let fail = |message: String| SlurmError::Sbatch {
        script: script.to_path_buf(),
        message,
    };
    let output = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .arg(script)
        .output()
        .map_err(|e| {
            fail(format!(
                "cannot run sbatch ({e}); is Slurm installed here? The scripts are written, \
                 and can be submitted on a login node"
            ))
        })?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        return Err(fail(format!("{}: {}", output.status, stderr.trim())));
    }
    // On a federation `--parsable` prints `id;cluster`.
    let id = stdout
        .trim()
        .split(';')
        .next()
        .unwrap_or_default()
        .to_string();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(fail(format!("printed no job id: '{}'", stdout.trim())));
    }
    Ok(id)
}

/// Submits the array job, then the merge job to run after it succeeds.
pub fn submit(scripts: &Scripts) -> Result<Submitted, SlurmError> {
    let array = sbatch(&[], &scripts.array)?;
    let merge = sbatch(&[format!("--dependency=afterok:{array}")], &scripts.merge)?;
    Ok(Submitted { array, merge })
}

/// A run in stages, each needing the one before (`readings`: its confirmation reads
/// the screening), as a chain of Slurm jobs under `DIR/slurm/`:
/// - `array.sbatch`: tasks 1 to N, task I running the command with `--shard I/N
///   --resume --out DIR`, which runs shard I of the first stage not yet complete into
///   `DIR/<stage>.shard-I-of-N`; submitted once per stage;
/// - `merge-<stage>.sbatch`: that stage's N shards merged into `DIR/<stage>`;
/// - `finish.sbatch`: the command once more, unsharded, which reads every stage back and
///   writes what follows from them;
/// - `submit.sh`: the chain, each job held until the one before succeeds (`afterok`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StagedJob {
    /// The job's name, program, command, tasks, folder and resources; its
    /// `merge_flags` are passed to every merge.
    pub job: SlurmJob,
    /// The stages in order, each the name of its folder in `DIR`.
    pub stages: Vec<String>,
}

/// The scripts of a [`StagedJob`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StagedScripts {
    pub array: PathBuf,
    /// By stage, in order.
    pub merges: Vec<PathBuf>,
    pub finish: PathBuf,
    pub submit: PathBuf,
}

/// The script that finishes a staged run.
pub const FINISH_SCRIPT: &str = "finish.sbatch";

impl StagedJob {
    fn merge_name(stage: &str) -> String {
        format!("merge-{stage}.sbatch")
    }

    /// The array job: task I runs its shard of the first stage not yet complete.
    pub fn array_script(&self) -> String {
        let j = &self.job;
        let n = j.tasks;
        let out = quote(&j.out.display().to_string());
        let comment = format!(
            "# cooplearn {name}: {n} array tasks, task I running shard I/{n} of the first\n\
             # stage not yet complete (written by `cooplearn slurm`); submitted once per\n\
             # stage by submit.sh. Resubmit one task I with\n",
            name = j.name
        );
        let setup = format!(
            "# --resume refuses a folder that does not exist, so the task makes it.\n\
             mkdir -p {out}\n"
        );
        j.array_job(&comment, "shard-%a-%A.log", &setup, &out)
    }

    /// The merge job of `stage`: its shards merged into `DIR/<stage>`.
    pub fn merge_script(&self, stage: &str) -> String {
        let j = &self.job;
        let out = j.out.join(stage);
        let comment = format!(
            "# cooplearn {name}: merges the {n} shards of stage {stage} into {out}.\n",
            name = j.name,
            n = j.tasks,
            out = out.display(),
        );
        let shards = (1..=j.tasks)
            .map(|i| j.out.join(format!("{stage}.shard-{i}-of-{}", j.tasks)))
            .collect();
        j.merge_job(&comment, &format!("merge-{stage}"), &out, shards)
    }

    /// The last job: the command unsharded over the complete stages.
    pub fn finish_script(&self) -> String {
        let j = &self.job;
        let mut words = vec![j.program.display().to_string()];
        words.extend(j.command.iter().cloned());
        format!(
            "#!/bin/bash\n\
             # cooplearn {name}: every stage is merged; reads them back and finishes.\n\
             #SBATCH --kill-on-invalid-dep=yes\n\
             {directives}\
             set -euo pipefail\n\
             exec {command} \\\n    \
             --threads \"${{SLURM_CPUS_PER_TASK:-1}}\" --out {out}\n",
            name = j.name,
            directives = j.directives(
                &format!("cooplearn-{}-finish", j.name),
                j.cpus_per_task,
                "finish.log"
            ),
            command = command_line(&words),
            out = quote(&j.out.display().to_string()),
        )
    }

    /// Every submission by hand, each job after the one before succeeds.
    pub fn submit_script(&self) -> String {
        let dir = self.job.slurm_dir();
        let script = |name: &str| quote(&dir.join(name).display().to_string());
        let mut s = format!(
            "#!/bin/bash\n\
             # Submits cooplearn {name} stage by stage: the array, then the stage's merge,\n\
             # for each of its {count} stages, then the job that finishes it.\n\
             set -euo pipefail\n\
             after=\"\"\n\
             submit() {{ local id; id=$(sbatch --parsable $after \"$1\"); id=\"${{id%%;*}}\"; after=\"--dependency=afterok:$id\"; echo \"$2 $id\"; }}\n",
            name = self.job.name,
            count = self.stages.len(),
        );
        for stage in &self.stages {
            s.push_str(&format!(
                "submit {} 'array job ({stage})'\nsubmit {} 'merge job ({stage})'\n",
                script(ARRAY_SCRIPT),
                script(&Self::merge_name(stage)),
            ));
        }
        s.push_str(&format!("submit {} 'finish job'\n", script(FINISH_SCRIPT)));
        s
    }

    /// Writes every script (and makes the logs folder).
    pub fn write(&self) -> Result<StagedScripts, SlurmError> {
        self.job.check()?;
        let logs = self.job.logs();
        std::fs::create_dir_all(&logs).map_err(|source| SlurmError::Io {
            path: logs.clone(),
            source,
        })?;
        let dir = self.job.slurm_dir();
        let scripts = StagedScripts {
            array: dir.join(ARRAY_SCRIPT),
            merges: self
                .stages
                .iter()
                .map(|s| dir.join(Self::merge_name(s)))
                .collect(),
            finish: dir.join(FINISH_SCRIPT),
            submit: dir.join(SUBMIT_SCRIPT),
        };
        let mut files = vec![(scripts.array.clone(), self.array_script().into_bytes())];
        for (stage, path) in self.stages.iter().zip(&scripts.merges) {
            files.push((path.clone(), self.merge_script(stage).into_bytes()));
        }
        files.push((scripts.finish.clone(), self.finish_script().into_bytes()));
        files.push((scripts.submit.clone(), self.submit_script().into_bytes()));
        crate::files::write_all_atomically(&files)
            .map_err(|(path, source)| SlurmError::Io { path, source })?;
        Ok(scripts)
    }
}

/// Submits a staged run's chain: for each stage its array and then its merge, then the
/// finishing job, each held until the one before succeeds. The ids, in that order.
pub fn submit_staged(scripts: &StagedScripts) -> Result<Vec<String>, SlurmError> {
    let mut chain: Vec<&Path> = Vec::new();
    for merge in &scripts.merges {
        chain.extend([scripts.array.as_path(), merge.as_path()]);
    }
    chain.push(&scripts.finish);
    let mut ids: Vec<String> = Vec::new();
    for script in chain {
        let after: Vec<String> = ids
            .last()
            .map(|id| format!("--dependency=afterok:{id}"))
            .into_iter()
            .collect();
        ids.push(sbatch(&after, script)?);
    }
    Ok(ids)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job() -> SlurmJob {
        SlurmJob {
            name: "sweep-k".to_string(),
            program: PathBuf::from("/opt/cooplearn/bin/cooplearn"),
            command: [
                "sweep-k",
                "--trials",
                "100",
                "--testbed",
                "/data/it's here.txt",
            ]
            .map(String::from)
            .to_vec(),
            merge_flags: vec!["--include-censored".to_string()],
            tasks: 4,
            out: PathBuf::from("/scratch/k"),
            partition: Some("short".to_string()),
            time: Some("2:00:00".to_string()),
            cpus_per_task: 8,
        }
    }

    /// Runs `script` through bash with `vars` set and `exec` replaced by `echo`, and
    /// returns the command line it would have run.
    fn run_as_bash(script: &str, vars: &[(&str, &str)]) -> String {
        // Nor is the task's folder made: the paths are the fixture's, not this machine's.
        let script = script
            .replace("exec ", "printf '%s\\n' ")
            .replace("mkdir -p ", ": ");
        let out = Command::new("bash")
            .arg("-c")
            .arg(script)
            .envs(vars.iter().copied())
            .output()
            .expect("bash runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    }

    #[test]
    fn array_tasks_each_run_their_own_shard_resuming_it() {
        let s = job().array_script();
        assert!(s.starts_with("#!/bin/bash\n"), "{s}");
        for line in [
            "#SBATCH --array=1-4\n",
            "#SBATCH --job-name=cooplearn-sweep-k\n",
            "#SBATCH --cpus-per-task=8\n",
            "#SBATCH --partition=short\n",
            "#SBATCH --time=2:00:00\n",
            "#SBATCH --output=/scratch/k/slurm/logs/shard-%a.log\n",
        ] {
            assert!(s.contains(line), "{line} in\n{s}");
        }
        // The words bash would run for task 3 on 8 CPUs: quoting survives, the shard,
        // threads and folder are the task's own.
        let words = run_as_bash(
            &s,
            &[("SLURM_ARRAY_TASK_ID", "3"), ("SLURM_CPUS_PER_TASK", "8")],
        );
        let want = [
            "/opt/cooplearn/bin/cooplearn",
            "sweep-k",
            "--trials",
            "100",
            "--testbed",
            "/data/it's here.txt",
            "--shard",
            "3/4",
            "--threads",
            "8",
            "--resume",
            "--out",
            "/scratch/k/slurm/shard-3-of-4",
        ];
        assert_eq!(words.lines().collect::<Vec<_>>(), want);
        // Every #SBATCH line comes before the first command, or Slurm ignores it.
        let first_command = s.find("set -euo").unwrap();
        assert!(s.rfind("#SBATCH").unwrap() < first_command);
    }

    #[test]
    fn without_cpus_per_task_in_the_environment_a_task_runs_one_thread() {
        let words = run_as_bash(&job().array_script(), &[("SLURM_ARRAY_TASK_ID", "1")]);
        assert!(words.contains("--threads\n1\n"), "{words}");
        assert!(words.contains("1/4\n"), "{words}");
    }

    #[test]
    fn the_merge_job_merges_every_shard_into_the_output_folder() {
        let s = job().merge_script();
        assert!(s.contains("#SBATCH --kill-on-invalid-dep=yes\n"), "{s}");
        assert!(
            s.contains("#SBATCH --job-name=cooplearn-sweep-k-merge\n"),
            "{s}"
        );
        assert!(s.contains("#SBATCH --cpus-per-task=1\n"), "{s}");
        assert!(
            s.contains("#SBATCH --output=/scratch/k/slurm/logs/merge.log\n"),
            "{s}"
        );
        let words = run_as_bash(&s, &[]);
        let want = [
            "/opt/cooplearn/bin/cooplearn",
            "merge",
            "--force",
            "--include-censored",
            "--out",
            "/scratch/k",
            "/scratch/k/slurm/shard-1-of-4",
            "/scratch/k/slurm/shard-2-of-4",
            "/scratch/k/slurm/shard-3-of-4",
            "/scratch/k/slurm/shard-4-of-4",
        ];
        assert_eq!(words.lines().collect::<Vec<_>>(), want);
    }

    #[test]
    fn the_submit_script_holds_the_merge_until_the_array_succeeds() {
        let s = job().submit_script();
        assert!(
            s.contains("array=$(sbatch --parsable '/scratch/k/slurm/array.sbatch')"),
            "{s}"
        );
        assert!(
            s.contains(
                "merge=$(sbatch --parsable --dependency=afterok:\"$array\" \
                 '/scratch/k/slurm/merge.sbatch')"
            ),
            "{s}"
        );
    }

    #[test]
    fn no_partition_or_time_leaves_them_to_the_cluster() {
        let j = SlurmJob {
            partition: None,
            time: None,
            ..job()
        };
        for s in [j.array_script(), j.merge_script()] {
            assert!(!s.contains("--partition") && !s.contains("--time"), "{s}");
        }
    }

    #[test]
    fn values_slurm_cannot_take_are_refused_naming_the_flag() {
        let cases: Vec<(SlurmJob, &str)> = vec![
            (
                SlurmJob { tasks: 0, ..job() },
                "--tasks: must be at least 1",
            ),
            (
                SlurmJob {
                    cpus_per_task: 0,
                    ..job()
                },
                "--cpus-per-task: must be at least 1",
            ),
            (
                SlurmJob {
                    out: PathBuf::from("/scratch/my results"),
                    ..job()
                },
                "--out: '/scratch/my results' holds white space",
            ),
            (
                SlurmJob {
                    out: PathBuf::from("/scratch/100%"),
                    ..job()
                },
                "or '%'",
            ),
            (
                SlurmJob {
                    partition: Some("a b".to_string()),
                    ..job()
                },
                "--partition: 'a b' is not a partition name",
            ),
            (
                SlurmJob {
                    time: Some("two hours".to_string()),
                    ..job()
                },
                "--time: 'two hours' is not a Slurm time limit",
            ),
            (
                SlurmJob {
                    out: PathBuf::from("relative"),
                    ..job()
                },
                "absolute",
            ),
        ];
        for (j, want) in cases {
            let e = j.check().unwrap_err().to_string();
            assert!(e.contains(want), "{e} should contain {want}");
        }
        for t in ["90", "30:00", "2:00:00", "1-00", "1-12:00:00"] {
            let j = SlurmJob {
                time: Some(t.to_string()),
                ..job()
            };
            assert!(j.check().is_ok(), "{t}");
        }
    }

    #[test]
    fn writing_lays_out_the_scripts_and_logs_folder() {
        let dir = crate::files::scratch("slurm-write");
        let j = SlurmJob {
            out: dir.join("out"),
            ..job()
        };
        let s = j.write().unwrap();
        assert_eq!(std::fs::read_to_string(&s.array).unwrap(), j.array_script());
        assert_eq!(std::fs::read_to_string(&s.merge).unwrap(), j.merge_script());
        assert_eq!(
            std::fs::read_to_string(&s.submit).unwrap(),
            j.submit_script()
        );
        assert!(dir.join("out/slurm/logs").is_dir());
        // A job Slurm could not take writes nothing.
        let bad = SlurmJob {
            tasks: 0,
            out: dir.join("bad"),
            ..job()
        };
        assert!(bad.write().is_err());
        assert!(!dir.join("bad").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
