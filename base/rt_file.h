/* Reading a whole input file (tyre, road) with the project's error conventions. */
#ifndef RT_FILE_H
#define RT_FILE_H

#include <stddef.h>
#include <stdio.h>

#include "rt_error.h"

/**
 * Open a regular file for reading ("rb"). Directories, pipes and devices are refused with
 * "path: not a regular file": they are never input files, and opening a FIFO with no writer
 * would block, so the open itself does not block (O_NONBLOCK, cleared once it is a file).
 * *size (may be NULL) gets the file's size.
 */
int rt_open_regular(const char *path, FILE **out, size_t *size, rt_err *e);

/**
 * Read a regular file into a malloc'd buffer (NUL-terminated beyond *len); refused as in
 * rt_open_regular, and above max_bytes.
 */
int rt_read_file(const char *path, size_t max_bytes, unsigned char **out, size_t *len, rt_err *e);

#endif
