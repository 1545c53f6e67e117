// Empty: this object library exists to build the precompiled header the components share.
