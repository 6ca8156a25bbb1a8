# process-level tests of the tools are added here
