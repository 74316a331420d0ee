#include "bench/child_process.h"

#include "util/error.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

extern char** environ;

namespace isocut {

namespace fs = std::filesystem;

fs::path siblingApp(const char* name)
{
    std::error_code ec;
    const auto self = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return {};
    const auto p = self.parent_path() / name;
    return fs::exists(p) ? p : fs::path{};
}

namespace {

std::vector<char*> argvOf(std::vector<std::string>& all)
{
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    return argv;
}

}  // namespace

std::size_t childPeakRss(const fs::path& exe, const std::vector<std::string>& args)
{
    std::vector<std::string> all{exe.string()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv = argvOf(all);
    pid_t pid = 0;
    if (posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
        throw Error("cannot run " + exe.string());
    int status = 0;
    rusage use{};
    if (wait4(pid, &status, 0, &use) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw Error(exe.string() + " failed (status " + std::to_string(status) + ") on " + args.front());
    return std::size_t(use.ru_maxrss) * 1024;  // Linux: kilobytes
}

ChildOutput runChild(const std::string& program, const std::vector<std::string>& args,
                     const std::vector<std::pair<std::string, std::string>>& env)
{
    std::vector<std::string> all{program};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv = argvOf(all);
    std::vector<std::string> envText;
    for (char** e = environ; *e; ++e) envText.emplace_back(*e);
    for (const auto& [k, v] : env) envText.push_back(k + "=" + v);
    std::vector<char*> envp = argvOf(envText);

    char name[] = "/tmp/isocut-child-XXXXXX";
    const int fd = mkstemp(name);
    if (fd < 0) throw Error("cannot make a temporary file for " + program + "'s output");
    ::unlink(name);  // gone when the descriptor closes
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fd, STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, fd, STDERR_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    pid_t pid = 0;
    const int started = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (started != 0) {
        ::close(fd);
        throw Error("cannot run " + program);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ChildOutput out;
    out.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    ::lseek(fd, 0, SEEK_SET);
    char buf[65536];
    for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) out.output.append(buf, std::size_t(n));
    ::close(fd);
    return out;
}

}  // namespace isocut
