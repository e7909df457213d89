/* A private Slurm cluster for tests: munged, slurmctld and one slurmd on 127.0.0.1, all
   configured and kept in one temporary folder (key, socket, slurm.conf, state, spool, logs), so
   nothing system-wide is read or changed. Clients find it through SLURM_CONF. The daemons run in
   the foreground as children of the test, die with it (PR_SET_PDEATHSIG) and are stopped by
   their process ids. Runs as root (SlurmUser=root), as CI does. */
#pragma once

#include <fcntl.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace ompl_scope_test
{
    namespace fs = std::filesystem;

    /** \brief A word for the shell, in single quotes. */
    inline std::string quote(const std::string &s)
    {
        std::string q = "'";
        for (char c : s)
            q += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return q + "'";
    }

    /** \brief Runs a shell command; returns its exit code and puts stdout+stderr into output. */
    inline int shell(const std::string &command, std::string &output)
    {
        output.clear();
        FILE *p = popen((command + " 2>&1").c_str(), "r");
        if (!p)
            return -1;
        char buf[4096];
        std::size_t n;
        while ((n = fread(buf, 1, sizeof buf, p)) > 0)
            output.append(buf, n);
        const int st = pclose(p);
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    }

    /** \brief Polls ready() every 0.2 s until it holds or timeout (s) passes; returns ready(). */
    inline bool waitFor(const std::function<bool()> &ready, double timeout)
    {
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
        while (!ready())
        {
            if (std::chrono::steady_clock::now() > end)
                return ready();
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
        return true;
    }

    /** \brief munged + slurmctld + slurmd in folder root (created, and removed by stop()). */
    class LocalSlurm
    {
    public:
        /** \brief Node name of the one slurmd. */
        static constexpr const char *kNode = "omplnode";

        /** \brief Starts the daemons; throws std::runtime_error (with their logs) when one does
            not come up within its timeout. */
        explicit LocalSlurm(std::string root) : root_(std::move(root))
        {
            fs::remove_all(root_);
            fs::create_directories(root_ + "/munge");
            for (const char *d : {"state", "spool", "log"})
                fs::create_directories(root_ + "/" + d);
            // munged wants its socket's folders traversable by everyone and nothing group- or
            // world-writable on the way.
            for (const auto &d : {root_, root_ + "/munge"})
                chmod(d.c_str(), 0755);
            // A test run inside a Slurm allocation must not hand its job's settings to sbatch.
            std::vector<std::string> inherited;
            for (char **e = environ; *e; ++e)
            {
                const std::string v = *e;
                if (v.rfind("SLURM_", 0) == 0 || v.rfind("SBATCH_", 0) == 0 || v.rfind("SALLOC_", 0) == 0)
                    inherited.push_back(v.substr(0, v.find('=')));
            }
            for (const auto &name : inherited)
                unsetenv(name.c_str());
            try
            {
                startMunge();
                writeConfig();
                setenv("SLURM_CONF", conf().c_str(), 1);
                start("slurmctld", {"slurmctld", "-D", "-f", conf()});
                start("slurmd", {"slurmd", "-D", "-N", kNode, "-f", conf()});
                std::string o;
                if (!waitFor(
                        [&] {
                            return shell("sinfo -h -n " + std::string(kNode) + " -o %T", o) == 0 &&
                                   o.rfind("idle", 0) == 0;
                        },
                        60))
                    throw std::runtime_error("the node did not become idle within 60 s (sinfo: " + o + ")" + logs());
            }
            catch (...)
            {
                stop();
                throw;
            }
        }

        ~LocalSlurm() { stop(); }
        LocalSlurm(const LocalSlurm &) = delete;
        LocalSlurm &operator=(const LocalSlurm &) = delete;

        /** \brief The slurm.conf clients use (SLURM_CONF is set to it). */
        std::string conf() const { return root_ + "/slurm.conf"; }

        /** \brief Cores the node offers. */
        unsigned cpus() const { return cpus_; }

        /** \brief The last lines of every daemon's log, for failure messages. */
        std::string logs() const
        {
            std::string all;
            for (const auto &kv : pids_)
            {
                std::string o;
                shell("tail -n 15 " + quote(root_ + "/log/" + kv.first + ".out"), o);
                all += "\n--- " + kv.first + " ---\n" + o;
            }
            return all;
        }

        /** \brief JobState of every task of job id (array tasks "id_i", or "id"), as scontrol
            reports it; empty once Slurm has forgotten the job. */
        std::map<std::string, std::string> states(const std::string &id) const
        {
            std::map<std::string, std::string> out;
            std::string o;
            if (shell("scontrol -o show job " + quote(id), o) != 0)
                return out;
            std::istringstream lines(o);
            std::string line;
            while (std::getline(lines, line))
            {
                const std::string task = field(line, "ArrayTaskId");
                const std::string name = task.empty() ? field(line, "JobId") : id + "_" + task;
                out[name] = field(line, "JobState") +
                            (field(line, "Reason") == "None" ? "" : " (" + field(line, "Reason") + ")");
            }
            return out;
        }

        /** \brief Cancels every job, waits (bounded) until the queue is empty, stops the daemons by
            pid (SIGTERM, then SIGKILL after 15 s) and removes the folder. Idempotent. */
        void stop()
        {
            if (pids_.count("slurmctld"))
            {
                std::string o;
                shell("scancel --user=" + std::to_string(getuid()), o);
                waitFor([&] { return shell("squeue -h", o) != 0 || o.empty(); }, 60);
            }
            for (const char *name : {"slurmd", "slurmctld", "munged"})
            {
                const auto it = pids_.find(name);
                if (it == pids_.end())
                    continue;
                kill(it->second, SIGTERM);
                int st = 0;
                if (!waitFor([&] { return waitpid(it->second, &st, WNOHANG) != 0; }, 15))
                {
                    kill(it->second, SIGKILL);
                    waitpid(it->second, &st, 0);
                }
                pids_.erase(it);
            }
            if (!root_.empty())
            {
                std::error_code ec;
                fs::remove_all(root_, ec);
                root_.clear();
            }
        }

    private:
        /** The value of key in one line of "scontrol -o" (space-separated key=value words). */
        static std::string field(const std::string &line, const std::string &key)
        {
            std::istringstream words(line);
            std::string w;
            while (words >> w)
                if (w.rfind(key + "=", 0) == 0)
                    return w.substr(key.size() + 1);
            return "";
        }

        /** Two TCP ports free on 127.0.0.1 (both held while looking, so they differ). */
        static std::pair<int, int> freePorts()
        {
            int fd[2] = {-1, -1}, port[2] = {0, 0};
            for (int i = 0; i < 2; ++i)
            {
                fd[i] = ::socket(AF_INET, SOCK_STREAM, 0);
                sockaddr_in a{};
                a.sin_family = AF_INET;
                a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
                socklen_t len = sizeof a;
                if (fd[i] >= 0 && bind(fd[i], (sockaddr *)&a, sizeof a) == 0 &&
                    getsockname(fd[i], (sockaddr *)&a, &len) == 0)
                    port[i] = ntohs(a.sin_port);
            }
            for (int f : fd)
                if (f >= 0)
                    close(f);
            if (port[0] == 0 || port[1] == 0)
                throw std::runtime_error("no free TCP ports on 127.0.0.1");
            return {port[0], port[1]};
        }

        void start(const std::string &name, const std::vector<std::string> &argv)
        {
            const std::string log = root_ + "/log/" + name + ".out";
            const pid_t parent = getpid();
            const pid_t pid = fork();
            if (pid < 0)
                throw std::runtime_error("fork failed for " + name);
            if (pid == 0)
            {
                // The daemon goes when the test goes, even when the test is killed.
                prctl(PR_SET_PDEATHSIG, SIGTERM);
                if (getppid() != parent)
                    _exit(1);
                const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
                if (fd >= 0)
                {
                    dup2(fd, 1);
                    dup2(fd, 2);
                    close(fd);
                }
                std::vector<char *> a;
                for (const auto &s : argv)
                    a.push_back(const_cast<char *>(s.c_str()));
                a.push_back(nullptr);
                execvp(a[0], a.data());
                _exit(127);
            }
            pids_[name] = pid;
            std::this_thread::sleep_for(std::chrono::milliseconds(300));
            int st = 0;
            if (waitpid(pid, &st, WNOHANG) == pid)
            {
                pids_.erase(name);
                throw std::runtime_error(name + " exited at start" + logs() + "\n--- " + name + " ---\n" + slurp(log));
            }
        }

        static std::string slurp(const std::string &path)
        {
            std::ifstream f(path);
            std::stringstream ss;
            ss << f.rdbuf();
            return ss.str();
        }

        void startMunge()
        {
            const std::string key = root_ + "/munge.key";
            {
                std::ifstream rnd("/dev/urandom", std::ios::binary);
                std::string bytes(1024, '\0');
                rnd.read(&bytes[0], (std::streamsize)bytes.size());
                std::ofstream(key, std::ios::binary) << bytes;
            }
            chmod(key.c_str(), 0400);
            start("munged", {"munged", "--foreground", "--origin=127.0.0.1", "--key-file=" + key,
                             "--socket=" + socket(), "--pid-file=" + root_ + "/munge/munged.pid",
                             "--log-file=" + root_ + "/log/munged.log", "--seed-file=" + root_ + "/munge/munged.seed"});
            std::string o;
            if (!waitFor(
                    [&]
                    {
                        return fs::exists(socket()) &&
                               shell("munge -n -S " + quote(socket()) + " | unmunge -S " + quote(socket()), o) == 0;
                    },
                    20))
                throw std::runtime_error("munged does not answer on " + socket() + ": " + o + logs());
        }

        std::string socket() const { return root_ + "/munge/munge.sock"; }

        void writeConfig()
        {
            cpus_ = std::max(1u, std::thread::hardware_concurrency());
            const auto ports = freePorts();
            std::ofstream c(conf());
            c << "ClusterName=omplscopetest\n"
              << "SlurmctldHost=localhost(127.0.0.1)\n"
              << "SlurmctldPort=" << ports.first << "\nSlurmdPort=" << ports.second << "\n"
              << "SlurmUser=root\nSlurmdUser=root\n"
              << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << socket() << "\n"
              << "StateSaveLocation=" << root_ << "/state\nSlurmdSpoolDir=" << root_ << "/spool\n"
              << "SlurmctldPidFile=" << root_ << "/slurmctld.pid\nSlurmdPidFile=" << root_ << "/slurmd.pid\n"
              << "SlurmctldLogFile=" << root_ << "/log/slurmctld.log\nSlurmdLogFile=" << root_
              << "/log/slurmd.log\n"
              // No cgroups, accounting or MPI: the minimum a batch job needs, in any container.
              << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nJobAcctGatherType=jobacct_gather/none\n"
              << "AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\nMpiDefault=none\n"
              << "MailProg=/bin/true\nSchedulerType=sched/backfill\n"
              << "SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
              // Finished jobs stay visible to scontrol (no accounting database to ask later).
              << "MinJobAge=900\nReturnToService=2\nSlurmdParameters=config_overrides\n"
              << "NodeName=" << kNode << " NodeHostname=localhost NodeAddr=127.0.0.1 CPUs=" << cpus_
              << " State=UNKNOWN\n"
              << "PartitionName=test Nodes=" << kNode << " Default=YES MaxTime=60 State=UP\n";
            if (!c)
                throw std::runtime_error(conf() + ": cannot write");
        }

        std::string root_;
        unsigned cpus_{1};
        std::map<std::string, pid_t> pids_;
    };
}  // namespace ompl_scope_test
