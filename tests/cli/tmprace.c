/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * tmprace.c - tmprace VICTIM OUT CMD...: runs CMD and, while it runs,
 * plants a symlink to VICTIM at OUT.tmp-PID (the temporary name ditherlab
 * used to unlink and then open, predictably) in a tight loop: the attack
 * of issue 12.  A writer that follows the link writes into VICTIM.
 * Built and run by tests/cli/t011-outputs.sh.
 */
#include <stdio.h>
#include <sys/wait.h>
#include <unistd.h>

int main(int argc, char **argv)
{
	char tmp[4200];
	int status;
	pid_t pid;

	if (argc < 4)
		return 2;
	pid = fork();
	if (pid == 0) {
		execv(argv[3], argv + 3);
		_exit(127);
	}
	snprintf(tmp, sizeof(tmp), "%s.tmp-%ld", argv[2], (long)pid);
	while (waitpid(pid, &status, WNOHANG) == 0)
		(void)symlink(argv[1], tmp);
	return 0;
}
