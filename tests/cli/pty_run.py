# pty_run.py CMD ARGS...: runs CMD with stdin, stdout and stderr on a
# pseudo-terminal (so isatty(stderr) holds) and prints all it wrote; the exit
# status is the command's. For tests/cli/test_progress.sh.
import os, pty, sys
pid, fd = pty.fork()
if pid == 0:
    os.execvp(sys.argv[1], sys.argv[1:])
out = b""
while True:
    try:
        d = os.read(fd, 65536)
    except OSError:
        break
    if not d:
        break
    out += d
_, status = os.waitpid(pid, 0)
sys.stdout.write(out.decode("utf-8", "replace"))
sys.exit(os.waitstatus_to_exitcode(status))
