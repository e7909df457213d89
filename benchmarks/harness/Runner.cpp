#include "harness/Runner.h"

#include "harness/Assemble.h"
#include "harness/RunOne.h"

#include <fcntl.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <thread>

namespace ompl_scope
{
    namespace harness
    {
        namespace
        {
            volatile std::sig_atomic_t stopRequested = 0;
            void onSignal(int)
            {
                stopRequested = 1;
            }

            std::string hms(double s)
            {
                char b[32];
                const long t = (long)(s + 0.5);
                if (t >= 3600)
                    std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
                else
                    std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
                return b;
            }

            pid_t launch(const std::string &self, const Job &job, const std::string &maps, double runTimeout)
            {
                std::filesystem::create_directories(job.dir);
                const std::string logPath = (std::filesystem::path(job.dir) / "child.log").string();
                std::vector<std::string> args = {self, "--run-one"};
                for (auto &a : runOneArgs(job, maps, runTimeout))
                    args.push_back(a);
                const pid_t pid = fork();
                if (pid == 0)
                {
                    signal(SIGINT, SIG_DFL);
                    signal(SIGTERM, SIG_DFL);
                    const int fd = open(logPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
                    if (fd >= 0)
                    {
                        dup2(fd, 1);
                        dup2(fd, 2);
                        close(fd);
                    }
                    std::vector<char *> a;
                    for (auto &s : args)
                        a.push_back(const_cast<char *>(s.c_str()));
                    a.push_back(nullptr);
                    execv(a[0], a.data());
                    _exit(127);
                }
                return pid;
            }
        }  // namespace

        unsigned availableCores()
        {
            unsigned cores = std::thread::hardware_concurrency();
            cpu_set_t set;
            if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
                cores = (unsigned)CPU_COUNT(&set);
            // A Slurm task sees every core of its node unless the cluster confines it (task plugin).
            if (const char *s = std::getenv("SLURM_CPUS_PER_TASK"))
            {
                const int n = std::atoi(s);
                if (n > 0 && (cores == 0 || (unsigned)n < cores))
                    cores = (unsigned)n;
            }
            return cores;
        }

        unsigned threadsPerRun(unsigned cores, int jobs)
        {
            return std::max(1u, cores / (unsigned)std::max(1, jobs));
        }

        BatchResult runBatch(const std::string &self, const std::vector<Job> &todo, std::size_t alreadyDone, int jobs,
                             const std::string &maps, double runTimeout,
                             const std::function<void(const Job &)> &onFinished)
        {
            BatchResult res;
            stopRequested = 0;
            struct sigaction sa = {}, oldInt = {}, oldTerm = {};
            sa.sa_handler = onSignal;
            sigemptyset(&sa.sa_mask);
            sigaction(SIGINT, &sa, &oldInt);
            sigaction(SIGTERM, &sa, &oldTerm);

            const std::size_t total = todo.size() + alreadyDone;
            const auto t0 = std::chrono::steady_clock::now();
            double busySeconds = 0.0;  // wall time of the runs finished here, for the ETA
            std::map<pid_t, std::pair<std::size_t, std::chrono::steady_clock::time_point>> running;
            std::size_t next = 0;
            bool forwarded = false;
            const bool tty = isatty(2) != 0;
            std::size_t lastShown = (std::size_t)-1;
            auto bar = [&]()
            {
                const std::size_t shown = res.finished + res.failed.size() + 1000000 * running.size();
                if (!tty && shown == lastShown)
                    return;  // into a file: one line per change, not five per second
                lastShown = shown;
                const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                const std::size_t done = alreadyDone + res.finished + res.failed.size();
                const std::size_t here = res.finished + res.failed.size();
                std::string eta = "?";
                if (here > 0)
                    eta = hms(busySeconds / here * (double)(total - done) / std::max(1, jobs));
                std::fprintf(stderr,
                             "%s[benchmark] %zu/%zu runs done (%zu failed), %zu running, elapsed %s, ETA %s   %s",
                             tty ? "\r" : "", done, total, res.failed.size(), running.size(), hms(el).c_str(),
                             eta.c_str(), tty ? "" : "\n");
                std::fflush(stderr);
            };
            while (next < todo.size() || !running.empty())
            {
                if (stopRequested && !forwarded)
                {
                    res.interrupted = true;
                    for (const auto &kv : running)
                        kill(kv.first, SIGINT);
                    forwarded = true;
                }
                while (!stopRequested && next < todo.size() && (int)running.size() < jobs)
                {
                    std::error_code ec;
                    std::filesystem::remove(recordPath(todo[next].dir), ec);
                    std::filesystem::remove(crashRecordPath(todo[next].dir), ec);
                    Job job = todo[next];
                    job.threads = threadsPerRun(availableCores(), jobs);
                    const pid_t pid = launch(self, job, maps, runTimeout);
                    running[pid] = {next, std::chrono::steady_clock::now()};
                    ++next;
                }
                if (stopRequested && running.empty())
                    break;
                int status = 0;
                const pid_t pid = waitpid(-1, &status, WNOHANG);
                if (pid > 0 && running.count(pid))
                {
                    const Job &job = todo[running[pid].first];
                    const double wall =
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - running[pid].second).count();
                    busySeconds += wall;
                    running.erase(pid);
                    const bool ok =
                        WIFEXITED(status) && WEXITSTATUS(status) == 0 && std::filesystem::exists(recordPath(job.dir));
                    if (ok)
                    {
                        ++res.finished;
                        onFinished(job);
                    }
                    else if (!(stopRequested && WIFSIGNALED(status)))
                    {
                        const std::string why = WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status)) :
                                                                      "exit " + std::to_string(WEXITSTATUS(status));
                        res.failed.push_back(job.problem + "/" + job.planner.label + "/" + std::to_string(job.run) +
                                             " (" + why + ", see " + job.dir + "/child.log)");
                        // In the log as OMPL logs a crashed run, so that the tables count it.
                        writeCrashRecord(job, why, wall);
                        std::fprintf(stderr, "\n[benchmark] run failed: %s\n", res.failed.back().c_str());
                    }
                    bar();
                    continue;
                }
                bar();
                std::this_thread::sleep_for(std::chrono::milliseconds(200));
            }
            bar();
            std::fprintf(stderr, "\n");
            sigaction(SIGINT, &oldInt, nullptr);
            sigaction(SIGTERM, &oldTerm, nullptr);
            return res;
        }
    }  // namespace harness
}  // namespace ompl_scope
