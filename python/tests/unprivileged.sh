#!/bin/sh
# Runs the command as the unprivileged user (65534) when root, as the project's tests do for
# anything that writes or deletes files; otherwise as is.
if [ "$(id -u)" = 0 ]; then
  exec setpriv --reuid=65534 --regid=65534 --clear-groups env HOME=/nonexistent "$@"
fi
exec "$@"
