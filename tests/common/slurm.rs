//! A private one-node Slurm cluster on localhost for the tests: munge with a key of its
//! own, slurmctld and slurmd from a generated slurm.conf, every state, spool, log and pid
//! file in one temporary folder, and only the daemons it started stopped when dropped.
//!
//! It needs Slurm's daemons (Debian: `apt-get install slurm-wlm munge`) and root, as
//! daemons that run jobs as their users do. Where either is missing the tests that start
//! one are built ignored (`cfg(no_slurm)`, tests/common/tools.rs); one that runs anyway
//! (under CI, or asked for with `--ignored`) fails in [`Cluster::start`], saying why.

use std::fs;
use std::net::TcpListener;
use std::os::unix::fs::{DirBuilderExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use super::tools;

/// The one node and partition of the cluster.
pub const NODE: &str = "cooplearn1";
pub const PARTITION: &str = "cooplearn";

pub struct Cluster {
    /// Everything the cluster writes.
    pub dir: PathBuf,
    conf: PathBuf,
    /// In start order; stopped in the reverse.
    daemons: Vec<(&'static str, Child)>,
}

/// The machine's short host name, which slurmctld must find in `SlurmctldHost`.
fn host_name() -> Result<String, String> {
    let name = fs::read_to_string("/proc/sys/kernel/hostname")
        .map_err(|e| format!("cannot read the host name: {e}"))?;
    Ok(name
        .trim()
        .split('.')
        .next()
        .unwrap_or_default()
        .to_string())
}

/// The node's real CPUs, sockets, cores and memory, as slurmd itself finds them
/// (`slurmd -C`), so that slurmd never drains the node for promising more.
fn node_hardware(slurmd: &Path) -> Result<String, String> {
    let o = Command::new(slurmd)
        .arg("-C")
        .output()
        .map_err(|e| format!("slurmd -C: {e}"))?;
    let text = String::from_utf8_lossy(&o.stdout);
    let line = text.lines().next().unwrap_or_default();
    let fields: Vec<&str> = line
        .split_whitespace()
        .filter(|f| !f.starts_with("NodeName="))
        .collect();
    if !fields.iter().any(|f| f.starts_with("CPUs=")) {
        return Err(format!("slurmd -C printed no CPUs: '{line}'"));
    }
    Ok(fields.join(" "))
}

/// A TCP port on localhost that nothing is listening on now.
fn free_port() -> Result<u16, String> {
    let l = TcpListener::bind("127.0.0.1:0").map_err(|e| format!("no free port: {e}"))?;
    Ok(l.local_addr().map_err(|e| e.to_string())?.port())
}

fn tail(path: &Path) -> String {
    let text = fs::read_to_string(path).unwrap_or_default();
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(20)..].join("\n")
}

impl Cluster {
    /// Starts a cluster for the test `test`, or fails it, saying what is missing and how
    /// to get it: a test that cannot run must not pass.
    pub fn start(test: &str) -> Cluster {
        if let Some(why) = tools::slurm_missing() {
            panic!("{test} cannot run here: {why}; {}", tools::SLURM_HOW);
        }
        match Cluster::start_in(test) {
            Ok(c) => c,
            Err(e) => panic!("{test}: the one-node Slurm cluster did not come up: {e}"),
        }
    }

    fn start_in(name: &str) -> Result<Cluster, String> {
        // Short: slurmstepd's socket paths under it must fit in 108 bytes.
        static STARTED: AtomicUsize = AtomicUsize::new(0);
        let n = STARTED.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("cooplearn-slurm-{}-{n}", std::process::id()));
        eprintln!(
            "{name}: starting a one-node Slurm cluster in {}",
            dir.display()
        );
        let _ = fs::remove_dir_all(&dir);
        for sub in ["", "munge", "state", "spool", "log"] {
            fs::DirBuilder::new()
                .mode(0o700)
                .recursive(true)
                .create(dir.join(sub))
                .map_err(|e| format!("{}: {e}", dir.join(sub).display()))?;
        }
        let mut cluster = Cluster {
            conf: dir.join("slurm.conf"),
            dir,
            daemons: Vec::new(),
        };
        // Dropping `cluster` on any error below stops whatever had started.
        cluster.start_munge()?;
        cluster.write_conf()?;
        let conf = cluster.conf.display().to_string();
        let slurmctld = tools::find("slurmctld").expect("checked");
        cluster.spawn("slurmctld", &slurmctld, &["-D", "-f", &conf])?;
        let slurmd = tools::find("slurmd").expect("checked");
        cluster.spawn("slurmd", &slurmd, &["-D", "-N", NODE, "-f", &conf])?;
        cluster.wait_until("the node is idle", Duration::from_secs(60), |c| {
            let o = c.command("sinfo").args(["-h", "-N", "-o", "%T"]).output();
            o.is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle")
        })?;
        Ok(cluster)
    }

    fn start_munge(&mut self) -> Result<(), String> {
        let key = self.dir.join("munge/munge.key");
        let mut bytes = vec![0u8; 1024];
        fs::File::open("/dev/urandom")
            .and_then(|mut f| std::io::Read::read_exact(&mut f, &mut bytes))
            .map_err(|e| format!("/dev/urandom: {e}"))?;
        fs::write(&key, &bytes).map_err(|e| format!("{}: {e}", key.display()))?;
        fs::set_permissions(&key, fs::Permissions::from_mode(0o600))
            .map_err(|e| format!("{}: {e}", key.display()))?;
        let d = |f: &str| self.dir.join(f).display().to_string();
        let args = [
            "--foreground".to_string(),
            // Runs as root, which munged only warns about when forced.
            "--force".to_string(),
            format!("--key-file={}", d("munge/munge.key")),
            format!("--socket={}", d("munge/socket")),
            format!("--pid-file={}", d("munge/munged.pid")),
            format!("--seed-file={}", d("munge/seed")),
            format!("--log-file={}", d("log/munged.log")),
        ];
        let munged = tools::find("munged").expect("checked");
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        self.spawn("munged", &munged, &args)?;
        let socket = self.dir.join("munge/socket");
        self.wait_until("munged's socket", Duration::from_secs(20), |_| {
            socket.exists()
        })
    }

    fn write_conf(&self) -> Result<(), String> {
        let d = |f: &str| self.dir.join(f).display().to_string();
        let host = host_name()?;
        let hardware = node_hardware(&tools::find("slurmd").expect("checked"))?;
        let conf = format!(
            "# A private one-node cluster for cooplearn's tests (tests/common/slurm.rs).\n\
             ClusterName=cooplearn-test\n\
             SlurmctldHost={host}(127.0.0.1)\n\
             SlurmctldPort={ctld_port}\n\
             SlurmdPort={d_port}\n\
             SlurmUser=root\n\
             SlurmdUser=root\n\
             AuthType=auth/munge\n\
             CredType=cred/munge\n\
             AuthInfo=socket={socket}\n\
             StateSaveLocation={state}\n\
             SlurmdSpoolDir={spool}\n\
             SlurmctldPidFile={ctld_pid}\n\
             SlurmdPidFile={d_pid}\n\
             SlurmctldLogFile={ctld_log}\n\
             SlurmdLogFile={d_log}\n\
             ProctrackType=proctrack/linuxproc\n\
             TaskPlugin=task/none\n\
             SelectType=select/cons_tres\n\
             SelectTypeParameters=CR_Core\n\
             MpiDefault=none\n\
             JobAcctGatherType=jobacct_gather/none\n\
             AccountingStorageType=accounting_storage/none\n\
             JobCompType=jobcomp/none\n\
             MailProg=/bin/true\n\
             ReturnToService=2\n\
             KillWait=5\n\
             NodeName={NODE} NodeAddr=127.0.0.1 NodeHostname={host} {hardware} State=UNKNOWN\n\
             PartitionName={PARTITION} Nodes={NODE} Default=YES MaxTime=INFINITE State=UP\n",
            ctld_port = free_port()?,
            d_port = free_port()?,
            socket = d("munge/socket"),
            state = d("state"),
            spool = d("spool"),
            ctld_pid = d("slurmctld.pid"),
            d_pid = d("slurmd.pid"),
            ctld_log = d("log/slurmctld.log"),
            d_log = d("log/slurmd.log"),
        );
        fs::write(&self.conf, conf).map_err(|e| format!("{}: {e}", self.conf.display()))
    }

    /// Starts one daemon in the foreground, as a child whose pid is ours to stop.
    fn spawn(&mut self, name: &'static str, program: &Path, args: &[&str]) -> Result<(), String> {
        let log = |ext: &str| {
            let path = self.dir.join(format!("log/{name}.{ext}"));
            fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))
        };
        let child = Command::new(program)
            .args(args)
            .env("SLURM_CONF", &self.conf)
            .stdin(Stdio::null())
            .stdout(log("stdout")?)
            .stderr(log("stderr")?)
            .spawn()
            .map_err(|e| format!("{}: {e}", program.display()))?;
        self.daemons.push((name, child));
        Ok(())
    }

    /// Polls `ready` until it holds, failing if `limit` passes or a daemon has exited.
    fn wait_until(
        &mut self,
        what: &str,
        limit: Duration,
        ready: impl Fn(&Cluster) -> bool,
    ) -> Result<(), String> {
        let start = Instant::now();
        loop {
            if ready(self) {
                return Ok(());
            }
            for (name, child) in &mut self.daemons {
                if let Ok(Some(status)) = child.try_wait() {
                    return Err(format!(
                        "{name} exited ({status}) while waiting for {what}:\n{}\n{}",
                        tail(&self.dir.join(format!("log/{name}.stderr"))),
                        tail(&self.dir.join(format!("log/{name}.log")))
                    ));
                }
            }
            if start.elapsed() > limit {
                return Err(format!(
                    "no {what} after {limit:?}; logs in {}",
                    self.dir.display()
                ));
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// A Slurm client command (sbatch, squeue, scontrol...) talking to this cluster.
    pub fn command(&self, program: &str) -> Command {
        let mut c = Command::new(tools::find(program).unwrap_or_else(|| PathBuf::from(program)));
        c.env("SLURM_CONF", &self.conf);
        c
    }

    /// The path of the cluster's slurm.conf, for a program that runs Slurm's clients.
    pub fn conf(&self) -> &Path {
        &self.conf
    }

    /// The state of job `id` (`PENDING`, `RUNNING`, `COMPLETED`, `FAILED`, ...); for an
    /// array job, that of each of its tasks, one a line.
    pub fn job_states(&self, id: &str) -> String {
        let o = self
            .command("scontrol")
            .args(["-o", "show", "job", id])
            .output()
            .expect("scontrol runs");
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .filter_map(|l| {
                l.split_whitespace()
                    .find_map(|f| f.strip_prefix("JobState="))
                    .map(str::to_string)
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// Waits until job `id` (every task, for an array) has ended, and returns its states.
    pub fn wait_for(&self, id: &str, limit: Duration) -> String {
        let start = Instant::now();
        let ended = [
            "COMPLETED",
            "FAILED",
            "CANCELLED",
            "TIMEOUT",
            "NODE_FAIL",
            "OUT_OF_MEMORY",
        ];
        loop {
            let states = self.job_states(id);
            if !states.is_empty() && states.lines().all(|s| ended.contains(&s)) {
                return states;
            }
            assert!(
                start.elapsed() < limit,
                "job {id} still {states:?} after {limit:?}; the cluster's logs are in {}",
                self.dir.display()
            );
            std::thread::sleep(Duration::from_millis(200));
        }
    }

    /// Runs a client command to the end, returning its output.
    pub fn run(&self, program: &str, args: &[&str]) -> Output {
        self.command(program)
            .args(args)
            .output()
            .unwrap_or_else(|e| panic!("{program}: {e}"))
    }
}

impl Drop for Cluster {
    /// Cancels what is still queued, then stops the daemons it started, newest first,
    /// by their pids: SIGTERM, and SIGKILL for one that has not stopped in ten seconds.
    /// The folder goes too, unless a test failed, when its logs are worth reading.
    fn drop(&mut self) {
        if self.daemons.iter().any(|(n, _)| *n == "slurmctld") {
            let _ = self.command("scancel").args(["--user", "root"]).output();
        }
        while let Some((name, mut child)) = self.daemons.pop() {
            let _ = Command::new("kill")
                .args(["-TERM", &child.id().to_string()])
                .status();
            let start = Instant::now();
            while matches!(child.try_wait(), Ok(None)) && start.elapsed() < Duration::from_secs(10)
            {
                std::thread::sleep(Duration::from_millis(50));
            }
            if matches!(child.try_wait(), Ok(None)) {
                eprintln!("{name} ({}) ignored SIGTERM; killing it", child.id());
                let _ = child.kill();
                let _ = child.wait();
            }
        }
        if std::thread::panicking() {
            eprintln!(
                "the Slurm cluster's files are kept in {}",
                self.dir.display()
            );
        } else {
            let _ = fs::remove_dir_all(&self.dir);
        }
    }
}
