"""Where the services are (var dir, Redis, viewer address) and the processes that run them."""
