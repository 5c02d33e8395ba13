/* mapped_guard.c - SIGBUS from a truncated mapped input as exit 1 (mapped_guard.h). */
#include "mapped_guard.h"

#include "args.h"
#include "outputs.h"

#include <signal.h>
#include <string.h>
#include <unistd.h>

static const char *guarded_path;

/* Only async-signal-safe calls: write, unlink (in the outputs), _exit. */
static void on_sigbus(int sig)
{
    (void)sig;
    static const char head[] = "isosurf: ", tail[] = ": the file was truncated while it was "
                                                     "read (SIGBUS on its mapping)\n";
    if (write(STDERR_FILENO, head, sizeof head - 1) < 0 ||
        write(STDERR_FILENO, guarded_path, strlen(guarded_path)) < 0 ||
        write(STDERR_FILENO, tail, sizeof tail - 1) < 0) {
        /* nothing more to say */
    }
    cli_outputs_remove_pending_now();
    _exit(CLI_FAIL);
}

void cli_guard_mapped_input(const char *path)
{
    guarded_path = path;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigbus;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGBUS, &sa, NULL);
}
