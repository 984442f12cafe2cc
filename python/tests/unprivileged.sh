#!/bin/sh
# Runs the command as the unprivileged user (65534) when root, as the project's tests do for
# anything that writes or deletes files; otherwise as is. When that user cannot read the tests or
# the built module (a checkout inside a root-only folder, e.g. mktemp -d), it runs as is: the tests
# write only in pytest's tmp_path.
here=$(dirname "$0")
if [ "$(id -u)" = 0 ]; then
  if setpriv --reuid=65534 --regid=65534 --clear-groups sh -c \
       'test -r "$1/conftest.py" && { test -z "$2" || test -r "$2/contacto/__init__.py"; }' sh "$here" "${PYTHONPATH%%:*}" \
       2>/dev/null; then
    exec setpriv --reuid=65534 --regid=65534 --clear-groups env HOME=/nonexistent "$@"
  fi
  echo "unprivileged.sh: user 65534 cannot read $here or the module; running the tests as root (they write only in tmp_path)" >&2
fi
exec "$@"
