/* twb_data: where a program finds the data tiltwin ships (chassis files,
 * scenarios, DDS configurations): the folder the user points at, else
 * PREFIX/share/tiltwin of the installation the program itself runs from (so
 * an installed tree can be moved), never the source tree it was built from;
 * only a program still inside its build tree uses the source's config/. */
#ifndef TWB_DATA_H
#define TWB_DATA_H

#include <stddef.h>

/* The data folder into dir: $TILTWIN_DATA_DIR when set and non-empty, else
 * <folder of /proc/self/exe>/../share/tiltwin, or the source tree's config/
 * when the program runs from inside its build tree. Returns 0, or TWB_EIO
 * with a reason in err when the program's own path cannot be read. */
#define TWB_DATA_PATH_MAX 4096
int twb_data_dir(char dir[TWB_DATA_PATH_MAX], char *err, size_t errlen);

/* The readable file rel (e.g. "chassis/ecolog570d.json") in the data folder
 * into out (outlen bytes). Returns 0, or TWB_EIO with "cannot find 'rel': no
 * readable DIR/rel (set TILTWIN_DATA_DIR ...)" in err, naming where it looked. */
int twb_data_find(const char *rel, char *out, size_t outlen, char *err, size_t errlen);

/* The program `name` that ships beside the caller into out: in an
 * installation the file of that name in the caller's own folder
 * (PREFIX/bin), in the build tree built_path (the build knows where each
 * target lands: CMake's $<TARGET_FILE>). Returns 0, or TWB_EIO with "cannot
 * find the program 'name': no executable PATH" in err. */
int twb_data_program(const char *name, const char *built_path, char *out, size_t outlen, char *err,
                     size_t errlen);

#endif
