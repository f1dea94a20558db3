#include "interrupt.h"

#include <signal.h>
#include <string.h>
#include <unistd.h>

/* a signal handler has no context pointer: the flag is necessarily process-wide */
static volatile sig_atomic_t caught;

static void on_signal(int sig)
{
    static const char msg[] = "\nrotyre: interrupted: stopping at the next sample and writing the summary "
                              "(again to stop at once)\n";
    caught = sig;
    (void)!write(2, msg, sizeof msg - 1); /* async-signal-safe, unlike stdio */
}

void cli_interrupt_catch(void)
{
    if (caught) return; /* after the first signal the default action stays for the second */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    /* SA_RESETHAND: the second signal has its default action; SA_RESTART: I/O goes on */
    sa.sa_flags = SA_RESETHAND | SA_RESTART;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int cli_interrupted(void) { return caught; }
